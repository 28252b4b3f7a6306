# libFuzzer targets (STRANDLAB_FUZZ=ON, clang; tests/fuzz/run.sh). Only the sources the
# loaders and the scene parser need are compiled, all with ASan + UBSan and coverage
# instrumentation; tinyobjloader's implementation is compiled here too (the same header
# the Debian library is built from), so the OBJ fuzzer sees and checks its code. assimp
# stays the uninstrumented system library: its crashes are still caught, its coverage is not.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "STRANDLAB_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
find_package(glm REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(assimp REQUIRED)
find_path(TINYOBJ_INCLUDE_DIR tiny_obj_loader.h REQUIRED)

set(san -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
add_library(strandlab_fuzz_lib STATIC
  ${PROJECT_SOURCE_DIR}/pipeline/core/groom.cpp
  ${PROJECT_SOURCE_DIR}/pipeline/core/mesh.cpp
  ${PROJECT_SOURCE_DIR}/pipeline/core/procedural_groom.cpp
  ${PROJECT_SOURCE_DIR}/pipeline/core/scene.cpp
  ${PROJECT_SOURCE_DIR}/pipeline/core/params.cpp
  ${PROJECT_SOURCE_DIR}/pipeline/core/effect_params.cpp
  ${PROJECT_SOURCE_DIR}/pipeline/io/groom_dispatch.cpp
  ${PROJECT_SOURCE_DIR}/pipeline/io/hair_format.cpp
  ${PROJECT_SOURCE_DIR}/pipeline/io/hairsalon_format.cpp
  ${PROJECT_SOURCE_DIR}/pipeline/io/tfx_format.cpp
  ${PROJECT_SOURCE_DIR}/pipeline/io/mesh_io.cpp
  ${PROJECT_SOURCE_DIR}/pipeline/io/obj_format.cpp
  ${PROJECT_SOURCE_DIR}/pipeline/io/offline/ply_io.cpp
  ${PROJECT_SOURCE_DIR}/methods/baked_sh_file.cpp
  tinyobj_impl.cpp)
target_include_directories(strandlab_fuzz_lib PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/shaders ${TINYOBJ_INCLUDE_DIR})
target_compile_definitions(strandlab_fuzz_lib PUBLIC GLM_FORCE_XYZW_ONLY SPDLOG_FMT_EXTERNAL)
target_compile_options(strandlab_fuzz_lib PUBLIC ${san} PRIVATE -fsanitize=fuzzer-no-link)
target_link_libraries(strandlab_fuzz_lib PUBLIC glm::glm nlohmann_json::nlohmann_json fmt::fmt spdlog::spdlog
  assimp::assimp)
target_link_options(strandlab_fuzz_lib PUBLIC ${san})

set(STRANDLAB_FUZZ_TARGETS hair tfx4 tfx2 hairsalon obj ply scene baked_sh)
foreach(name ${STRANDLAB_FUZZ_TARGETS})
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE strandlab_fuzz_lib)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(fuzz_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
endforeach()
