# The SDK and the Debian packages of the whole build (label `package`, the
# release suite's only: they install and package what the build made).
foreach(test sdk deb)
  add_test(NAME Package.${test} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/${test}_test.sh ${PROJECT_BINARY_DIR}
           ${PROJECT_SOURCE_DIR} ${CMAKE_INSTALL_LIBDIR} ${PROJECT_VERSION})
  set_tests_properties(Package.${test} PROPERTIES LABELS package TIMEOUT 300)
endforeach()
