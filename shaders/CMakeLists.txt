# Every shaders/**/*.comp.glsl becomes bin/shaders/<name>.spv at build time.
# Shaders include shared C++/GLSL headers from shaders/shared/.
file(GLOB_RECURSE SHADER_SRC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.comp.glsl)
file(GLOB_RECURSE SHADER_INC CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.h ${CMAKE_CURRENT_SOURCE_DIR}/*.glsl)
list(FILTER SHADER_INC EXCLUDE REGEX ".*\\.comp\\.glsl$")
set(SPV_DIR ${CMAKE_BINARY_DIR}/bin/shaders)
set(SPV_FILES)
foreach(src ${SHADER_SRC})
  get_filename_component(fname ${src} NAME)
  string(REPLACE ".comp.glsl" ".spv" spvname ${fname})
  set(spv ${SPV_DIR}/${spvname})
  add_custom_command(OUTPUT ${spv}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${SPV_DIR}
    COMMAND ${GLSLANG_VALIDATOR} -V --target-env vulkan1.2 -S comp
            -I${CMAKE_CURRENT_SOURCE_DIR} -I${CMAKE_BINARY_DIR}/generated -o ${spv} ${src}
    DEPENDS ${src} ${SHADER_INC} ${CMAKE_BINARY_DIR}/generated/coverage_fit.h
    COMMENT "glslang ${fname}" VERBATIM)
  list(APPEND SPV_FILES ${spv})
endforeach()
add_custom_target(strandlab_shaders ALL DEPENDS ${SPV_FILES})
add_dependencies(strandlab_shaders strandlab_coverage_fit)
