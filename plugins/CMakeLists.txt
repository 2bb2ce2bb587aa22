# Each folder with a CMakeLists.txt is a plugin (or a group of plugins).
file(GLOB VGRASP_PLUGIN_DIRS LIST_DIRECTORIES true RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}" "*")
list(SORT VGRASP_PLUGIN_DIRS)
foreach(dir ${VGRASP_PLUGIN_DIRS})
  if(IS_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/${dir}" AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt")
    add_subdirectory(${dir})
  endif()
endforeach()
