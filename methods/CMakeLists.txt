# The runtime half of each method (methods/*.cpp) is part of strandlab_runtime (see
# pipeline/CMakeLists.txt). Here: the offline side (bakes in bake/, references and
# metrics in reference/) and the full `strandlab` executable.
if(STRANDLAB_OFFLINE)
  file(GLOB_RECURSE OFFLINE_SRC CONFIGURE_DEPENDS bake/*.cpp reference/*.cpp)
  add_library(strandlab_offline STATIC ${OFFLINE_SRC})
  target_link_libraries(strandlab_offline PUBLIC strandlab_app strandlab_io_offline embree TBB::tbb
    PRIVATE OpenEXR::OpenEXR)
  target_include_directories(strandlab_offline PRIVATE ${STB_INCLUDE_DIR})
  target_compile_definitions(strandlab_offline PRIVATE STRANDLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

  add_executable(strandlab ${PROJECT_SOURCE_DIR}/pipeline/app/main.cpp)
  target_compile_definitions(strandlab PRIVATE STRANDLAB_FULL=1)
  target_link_libraries(strandlab PRIVATE strandlab_offline)
  set_target_properties(strandlab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${STRANDLAB_BIN_DIR})
endif()
