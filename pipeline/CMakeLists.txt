# Library targets follow the folders. The runtime (core, io, gpu, stages, graph, the
# runtime half of each method) links Vulkan and header-only libraries only.


file(GLOB CORE_SRC CONFIGURE_DEPENDS core/*.cpp)
add_library(strandlab_core STATIC ${CORE_SRC})
target_include_directories(strandlab_core PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/shaders ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(strandlab_core PUBLIC glm::glm nlohmann_json::nlohmann_json fmt::fmt spdlog::spdlog Threads::Threads)
target_compile_definitions(strandlab_core PUBLIC GLM_FORCE_XYZW_ONLY SPDLOG_FMT_EXTERNAL)

file(GLOB IO_SRC CONFIGURE_DEPENDS io/*.cpp)
add_library(strandlab_io STATIC ${IO_SRC})
target_include_directories(strandlab_io PRIVATE ${STB_INCLUDE_DIR} ${TINYOBJ_INCLUDE_DIR})
target_link_libraries(strandlab_io PUBLIC strandlab_core PRIVATE ${TINYOBJ_LIBRARY})

file(GLOB GPU_SRC CONFIGURE_DEPENDS gpu/*.cpp)
add_library(strandlab_gpu STATIC ${GPU_SRC})
target_link_libraries(strandlab_gpu PUBLIC strandlab_core Vulkan::Vulkan)

file(GLOB RUNTIME_SRC CONFIGURE_DEPENDS stages/*.cpp effects/*.cpp *.cpp ${PROJECT_SOURCE_DIR}/methods/*.cpp)
add_library(strandlab_runtime STATIC ${RUNTIME_SRC})
target_link_libraries(strandlab_runtime PUBLIC strandlab_io strandlab_gpu)
add_dependencies(strandlab_runtime strandlab_shaders)
target_compile_definitions(strandlab_gpu PRIVATE STRANDLAB_SHADER_DIR="${STRANDLAB_BIN_DIR}/shaders")

# Runtime CLI commands (render, info, methods, inspect) and the runtime-only executable,
# which carries to a GPU machine with nothing but the Vulkan loader.
file(GLOB APP_SRC CONFIGURE_DEPENDS app/*.cpp)
list(FILTER APP_SRC EXCLUDE REGEX ".*/(main|gen_coverage_fit)\\.cpp$")
add_library(strandlab_app STATIC ${APP_SRC})
target_link_libraries(strandlab_app PUBLIC strandlab_runtime CLI11::CLI11)
target_include_directories(strandlab_app PRIVATE ${STB_INCLUDE_DIR})

add_executable(strandlab-rt app/main.cpp)
target_link_libraries(strandlab-rt PRIVATE strandlab_app)
set_target_properties(strandlab-rt PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${STRANDLAB_BIN_DIR})

if(STRANDLAB_OFFLINE)
  file(GLOB IO_OFFLINE_SRC CONFIGURE_DEPENDS io/offline/*.cpp)
  add_library(strandlab_io_offline STATIC ${IO_OFFLINE_SRC})
  target_link_libraries(strandlab_io_offline PUBLIC strandlab_io
    PRIVATE OpenEXR::OpenEXR OpenVDB::openvdb assimp::assimp TBB::tbb)
endif()

# The coverage-to-alpha fit is computed at build time (a numerical simulation of random
# opaque lines) and emitted as a header shared by C++ and GLSL.
add_executable(gen_coverage_fit app/gen_coverage_fit.cpp stages/coverage_fit.cpp)
target_include_directories(gen_coverage_fit PRIVATE ${PROJECT_SOURCE_DIR})
add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/generated/coverage_fit.h
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/generated
  COMMAND gen_coverage_fit ${CMAKE_BINARY_DIR}/generated/coverage_fit.h
  DEPENDS gen_coverage_fit COMMENT "fitting coverage-to-alpha polynomials")
add_custom_target(strandlab_coverage_fit DEPENDS ${CMAKE_BINARY_DIR}/generated/coverage_fit.h)
add_dependencies(strandlab_core strandlab_coverage_fit)
