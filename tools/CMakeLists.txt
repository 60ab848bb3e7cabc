# The programs of `alight` (tools/README.md): one command module a folder, above
# the plugins and drivers whose libraries they link.
foreach(tool campaign envelope detect render pad mavlink_inspect hil)
  add_subdirectory(${tool})
endforeach()
