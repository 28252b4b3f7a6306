# Library targets follow the folders and stack as cmake/layering.cmake says, each linking
# only downward. The runtime (core to app) links Vulkan and header-only libraries only; the
# offline side (io/offline here, methods/bake and methods/reference) sits on top.

file(GLOB CORE_SRC CONFIGURE_DEPENDS core/*.cpp)
add_library(strandlab_core STATIC ${CORE_SRC})
# shaders/shared: the structs and constants C++ and GLSL share, included as "shared/...".
strandlab_expose_headers(strandlab_core pipeline/core pipeline/core shaders/shared shared)
target_include_directories(strandlab_core PUBLIC ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(strandlab_core PUBLIC glm::glm nlohmann_json::nlohmann_json fmt::fmt spdlog::spdlog Threads::Threads)
target_compile_definitions(strandlab_core PUBLIC GLM_FORCE_XYZW_ONLY SPDLOG_FMT_EXTERNAL)

file(GLOB IO_SRC CONFIGURE_DEPENDS io/*.cpp)
add_library(strandlab_io STATIC ${IO_SRC})
strandlab_expose_headers(strandlab_io pipeline/io pipeline/io)
target_include_directories(strandlab_io PRIVATE ${STB_INCLUDE_DIR} ${TINYOBJ_INCLUDE_DIR})
target_link_libraries(strandlab_io PUBLIC strandlab_core PRIVATE ${TINYOBJ_LIBRARY})

file(GLOB GPU_SRC CONFIGURE_DEPENDS gpu/*.cpp)
add_library(strandlab_gpu STATIC ${GPU_SRC})
strandlab_expose_headers(strandlab_gpu pipeline/gpu pipeline/gpu)
target_link_libraries(strandlab_gpu PUBLIC strandlab_core Vulkan::Vulkan)
target_compile_definitions(strandlab_gpu PRIVATE STRANDLAB_SHADER_DIR="${STRANDLAB_BIN_DIR}/shaders")

# The production pipeline's passes (shaders/stages/*.h: the structs its passes share with GLSL).
file(GLOB STAGES_SRC CONFIGURE_DEPENDS stages/*.cpp)
add_library(strandlab_stages STATIC ${STAGES_SRC})
strandlab_expose_headers(strandlab_stages pipeline/stages pipeline/stages shaders/stages stages)
target_link_libraries(strandlab_stages PUBLIC strandlab_gpu strandlab_io)
add_dependencies(strandlab_stages strandlab_shaders)

# The effects a scene asks for, over the visibility methods (methods/CMakeLists.txt): the
# simulation shares the methods' density volume.
file(GLOB EFFECTS_SRC CONFIGURE_DEPENDS effects/*.cpp)
add_library(strandlab_effects STATIC effect.cpp ${EFFECTS_SRC})
strandlab_expose_headers(strandlab_effects pipeline/effects pipeline/effects pipeline/effect.h pipeline)
target_link_libraries(strandlab_effects PUBLIC strandlab_methods)

# The frame: the pass graph, the renderer, composition order, the atlas report.
add_library(strandlab_frame STATIC graph.cpp renderer.cpp composition.cpp atlas_report.cpp dual_scattering_table.cpp)
strandlab_expose_headers(strandlab_frame pipeline/graph.h pipeline pipeline/renderer.h pipeline
  pipeline/composition.h pipeline pipeline/atlas_report.h pipeline pipeline/dual_scattering_table.h pipeline)
target_link_libraries(strandlab_frame PUBLIC strandlab_effects)

# Everything that renders a frame on the GPU, for the app and the tests.
add_library(strandlab_runtime INTERFACE)
target_link_libraries(strandlab_runtime INTERFACE strandlab_frame)

# Runtime CLI commands (render, info, methods, inspect) and the runtime-only executable,
# which carries to a GPU machine with nothing but the Vulkan loader.
file(GLOB APP_SRC CONFIGURE_DEPENDS app/*.cpp)
list(FILTER APP_SRC EXCLUDE REGEX ".*/(main|gen_coverage_fit)\\.cpp$")
add_library(strandlab_app STATIC ${APP_SRC})
strandlab_expose_headers(strandlab_app pipeline/app pipeline/app)
target_link_libraries(strandlab_app PUBLIC strandlab_runtime CLI11::CLI11)
target_include_directories(strandlab_app PRIVATE ${STB_INCLUDE_DIR})

add_executable(strandlab-rt app/main.cpp)
target_link_libraries(strandlab-rt PRIVATE strandlab_app)
set_target_properties(strandlab-rt PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${STRANDLAB_BIN_DIR})

if(STRANDLAB_OFFLINE)
  file(GLOB IO_OFFLINE_SRC CONFIGURE_DEPENDS io/offline/*.cpp)
  add_library(strandlab_io_offline STATIC ${IO_OFFLINE_SRC})
  strandlab_expose_headers(strandlab_io_offline pipeline/io/offline pipeline/io/offline)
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
