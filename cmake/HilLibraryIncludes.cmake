# hil_library_includes(<target> <folder>...)
#
# Each target sees only the headers of the targets it links. Every source
# keeps including by its path from the project root ("drivers/can/...",
# "control/...", "plant/..."), so the root itself is never an include
# directory: instead each target gets a staging folder in the build tree,
#   ${CMAKE_BINARY_DIR}/include/<target>/<folder> -> ${PROJECT_SOURCE_DIR}/<folder>
# (one symbolic link per folder it owns, made at configure time), and exports
# that staging folder alone: PUBLIC for a compiled library (its own sources
# include their headers through it too), INTERFACE for a header-only one,
# PRIVATE for an executable. A header of a target not linked is then not on
# the include path and a wrong-way include fails to compile
# (tests/cmake/include_hygiene.cmake proves it).
function(hil_library_includes target)
  if(NOT ARGN)
    message(FATAL_ERROR "hil_library_includes(${target}): name at least one folder")
  endif()
  set(stage ${CMAKE_BINARY_DIR}/include/${target})
  foreach(folder IN LISTS ARGN)
    if(NOT IS_DIRECTORY ${PROJECT_SOURCE_DIR}/${folder})
      message(FATAL_ERROR "hil_library_includes(${target}): ${PROJECT_SOURCE_DIR}/${folder} is not a folder")
    endif()
    get_filename_component(parent ${stage}/${folder} DIRECTORY)
    file(MAKE_DIRECTORY ${parent})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder} ${stage}/${folder} SYMBOLIC)
  endforeach()
  get_target_property(type ${target} TYPE)
  if(type STREQUAL "INTERFACE_LIBRARY")
    set(scope INTERFACE)
  elseif(type STREQUAL "EXECUTABLE")
    set(scope PRIVATE)
  else()
    set(scope PUBLIC)
  endif()
  target_include_directories(${target} ${scope} ${stage})
endfunction()
