add_subdirectory(tutorial)
# Landing plugins, each in its own folder (added as they exist); of them the
# fuzz targets (fuzz/) link the vision library only.
set(landing_plugins vision exposure ptu nav control landing_taps)
if(ALIGHT_BUILD_FUZZERS)
  set(landing_plugins vision)
endif()
foreach(plugin ${landing_plugins})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${plugin}/CMakeLists.txt)
    add_subdirectory(${plugin})
  endif()
endforeach()
