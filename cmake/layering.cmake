# Layering the build enforces (issue 12). The libraries stack as
#   core < io, gpu < stages < methods < effects < frame < app < offline side
# and each one sees only its own headers and, through its PUBLIC links, those of the layers
# below. A library's headers are exposed as symbolic links under build/layers/<target>/, at
# the paths the sources include them by ("pipeline/core/scene.h"); no target has the source
# root on its include path, so including a header of a layer above fails to compile
# ("No such file or directory"). tests/layering/ holds the probes that check it.
#
# strandlab_expose_headers(<target> <what> <as> [<what> <as> ...]): <what> is a folder
# (its *.h, not its subfolders) or one header, relative to the source root; <as> is the
# include prefix the sources use for it.
function(strandlab_expose_headers target)
  set(view ${CMAKE_BINARY_DIR}/layers/${target})
  file(REMOVE_RECURSE ${view})
  set(args ${ARGN})
  while(args)
    list(POP_FRONT args what as)
    if(what MATCHES "\\.h$")
      set(headers ${PROJECT_SOURCE_DIR}/${what})
    else()
      file(GLOB headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${what}/*.h)
    endif()
    file(MAKE_DIRECTORY ${view}/${as})
    foreach(h ${headers})
      get_filename_component(name ${h} NAME)
      if(EXISTS ${view}/${as}/${name})
        message(FATAL_ERROR "${target}: two headers would be included as ${as}/${name} (${h})")
      endif()
      file(CREATE_LINK ${h} ${view}/${as}/${name} SYMBOLIC)
    endforeach()
  endwhile()
  target_include_directories(${target} PUBLIC ${view})
endfunction()
