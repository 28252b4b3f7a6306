# Probes of the layering the build enforces (cmake/layering.cmake): each probe is one source
# that includes one header, compiled with one library's usage requirements, and a test
# builds it. A lower layer including a header of a higher one must fail to compile because
# the header is not found; the controls (a layer including one below it) must compile, so
# the failures are not a broken build.
function(layering_probe name target header expect)
  set(src ${CMAKE_CURRENT_BINARY_DIR}/${name}.cpp)
  file(WRITE ${src} "#include \"${header}\"\n")
  add_library(layering_probe_${name} OBJECT EXCLUDE_FROM_ALL ${src})
  target_link_libraries(layering_probe_${name} PRIVATE ${target})
  add_test(NAME Layering.${name}
    COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target layering_probe_${name})
  # The probes run ninja in the build folder: one at a time.
  set_tests_properties(Layering.${name} PROPERTIES RESOURCE_LOCK build_folder)
  if(expect STREQUAL "fails")
    string(REPLACE "." "\\." pattern "${header}")
    set_tests_properties(Layering.${name} PROPERTIES
      PASS_REGULAR_EXPRESSION "${pattern}'?:? (No such file or directory|file not found)")
  endif()
endfunction()

layering_probe(CoreCannotIncludeIo strandlab_core pipeline/io/groom_io.h fails)
layering_probe(GpuCannotIncludeStages strandlab_gpu pipeline/stages/pass.h fails)
layering_probe(StagesCannotIncludeEffects strandlab_stages pipeline/effects/motion_vectors.h fails)
layering_probe(StagesCannotIncludeMethods strandlab_stages methods/visibility_method.h fails)
layering_probe(MethodsCannotIncludeTheFrame strandlab_methods pipeline/renderer.h fails)
layering_probe(MethodsCannotIncludeEffects strandlab_methods pipeline/effect.h fails)
layering_probe(RuntimeCannotIncludeOfflineIo strandlab_app pipeline/io/offline/vdb_io.h fails)
layering_probe(FrameCannotIncludeTheApp strandlab_frame pipeline/app/commands.h fails)
layering_probe(StagesSeeTheGpuLayer strandlab_stages pipeline/gpu/buffer.h compiles)
layering_probe(MethodsSeeTheStages strandlab_methods pipeline/stages/vertex_list.h compiles)
layering_probe(AppSeesTheFrame strandlab_app pipeline/renderer.h compiles)
