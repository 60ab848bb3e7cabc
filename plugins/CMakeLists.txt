add_subdirectory(tutorial)
# Landing plugins, each in its own folder (added as they exist).
foreach(plugin vision exposure ptu nav control landing_taps)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${plugin}/CMakeLists.txt)
    add_subdirectory(${plugin})
  endif()
endforeach()
