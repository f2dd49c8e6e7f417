# The simulator: one library per folder (physics/, net/, …), each with its own CMakeLists.txt.
# Only sim/physics/ includes Box2D.
file(GLOB sim_lists RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS */CMakeLists.txt)
list(SORT sim_lists)
foreach(list_file ${sim_lists})
  get_filename_component(dir ${list_file} DIRECTORY)
  add_subdirectory(${dir})
endforeach()
