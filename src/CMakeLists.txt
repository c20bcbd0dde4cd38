# One static library per module; each folder's CMakeLists.txt declares its own.
# Order follows the data flow: core -> image -> scenario -> model -> lattice/cost -> planner -> physics -> sim -> study (compare) and sweep.
foreach(dir core image scenario model lattice cost planner physics sim study sweep)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
