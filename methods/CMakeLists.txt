# The visibility methods' runtime half (methods/*.cpp; shaders/methods/*.h: the structs
# they share with GLSL, included as "shaders/methods/..." from C++ and as "methods/..."
# among themselves, as the shaders do) sits over the pipeline's passes.
file(GLOB METHODS_SRC CONFIGURE_DEPENDS *.cpp)
add_library(strandlab_methods STATIC ${METHODS_SRC})
strandlab_expose_headers(strandlab_methods methods methods shaders/methods shaders/methods shaders/methods methods)
target_link_libraries(strandlab_methods PUBLIC strandlab_stages)

# The offline side, on top of everything: bakes (bake/), references and metrics
# (reference/) and the full `strandlab` executable.
if(STRANDLAB_OFFLINE)
  file(GLOB_RECURSE OFFLINE_SRC CONFIGURE_DEPENDS bake/*.cpp reference/*.cpp)
  add_library(strandlab_offline STATIC ${OFFLINE_SRC})
  strandlab_expose_headers(strandlab_offline methods/bake methods/bake methods/reference methods/reference)
  target_link_libraries(strandlab_offline PUBLIC strandlab_app strandlab_io_offline embree TBB::tbb
    PRIVATE OpenEXR::OpenEXR)
  target_include_directories(strandlab_offline PRIVATE ${STB_INCLUDE_DIR})
  target_compile_definitions(strandlab_offline PRIVATE STRANDLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  add_executable(strandlab ${PROJECT_SOURCE_DIR}/pipeline/app/main.cpp)
  target_compile_definitions(strandlab PRIVATE STRANDLAB_FULL=1)
  target_link_libraries(strandlab PRIVATE strandlab_offline)
  set_target_properties(strandlab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${STRANDLAB_BIN_DIR})
endif()
