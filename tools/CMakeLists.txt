# Small user programs; each lives in its own folder and lands in build/bin.
foreach(program can-decode drive-emu ft-emu)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${program}/CMakeLists.txt)
    add_subdirectory(${program})
  endif()
endforeach()
