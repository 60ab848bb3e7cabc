# The SDK and the Debian packages (README.md, "Install").
#
# `cmake --install` writes, beside the runtime (programs, libalight.so, plugins,
# graphs, pads, cameras, DDS profiles), the dev component: the headers, the
# CMake package <libdir>/cmake/alight (alightConfig.cmake, its version file, the
# exported targets, AlightIdl.cmake) and <libdir>/pkgconfig/alight.pc.
# `cpack` (in the build folder) makes two .deb files of these components:
# alight (runtime) and alight-dev.

include(CMakePackageConfigHelpers)

set(ALIGHT_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/alight)
set(ALIGHT_IDL_INSTALL_DIR ${CMAKE_INSTALL_DATADIR}/alight/idl)

foreach(export alightTargets alightTapCdrTargets alightCliTargets alightLandingTargets)
  install(EXPORT ${export} NAMESPACE alight:: DESTINATION ${ALIGHT_CMAKE_INSTALL_DIR} COMPONENT dev)
endforeach()
configure_package_config_file(cmake/alightConfig.cmake.in ${PROJECT_BINARY_DIR}/package/alightConfig.cmake
  INSTALL_DESTINATION ${ALIGHT_CMAKE_INSTALL_DIR}
  PATH_VARS ALIGHT_IDL_INSTALL_DIR ALIGHT_PLUGIN_INSTALL_DIR)
# Before 1.0.0 a minor version may break the plugin ABI and the headers
# (CHANGELOG.md): 0.1.x satisfies a request for 0.1, 0.2 does not. From 1.0.0
# on this is SameMajorVersion's rule.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/package/alightConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/package/alightConfig.cmake ${PROJECT_BINARY_DIR}/package/alightConfigVersion.cmake
              cmake/AlightIdl.cmake cmake/idl_schema.cmake
        DESTINATION ${ALIGHT_CMAKE_INSTALL_DIR} COMPONENT dev)

# alight.pc names the prefix it is installed under, which only the install
# knows (cmake --install --prefix, or /usr in a .deb): written then, into the
# install folder itself (two installs at once share no file).
set(ALIGHT_PC_PREFIX "@ALIGHT_PC_PREFIX@")
configure_file(cmake/alight.pc.in ${PROJECT_BINARY_DIR}/package/alight.pc.in @ONLY)
install(CODE "
  file(READ \"${PROJECT_BINARY_DIR}/package/alight.pc.in\" pc)
  string(REPLACE \"@ALIGHT_PC_PREFIX@\" \"\${CMAKE_INSTALL_PREFIX}\" pc \"\${pc}\")
  set(pc_file \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_LIBDIR}/pkgconfig/alight.pc\")
  message(STATUS \"Installing: \${pc_file}\")
  file(WRITE \"\${pc_file}\" \"\${pc}\")
  list(APPEND CMAKE_INSTALL_MANIFEST_FILES \"\${pc_file}\")"
  COMPONENT dev)

install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/alight RENAME copyright COMPONENT runtime)
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/alight-dev RENAME copyright COMPONENT dev)

# Debian packages: one for the runtime (the programs, the library, the plugins
# and the data they read belong together: a plugin of one version does not load
# into another's alight), one -dev for building plugins against it.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME alight)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(CPACK_PACKAGE_CONTACT "alight maintainers <maintainers@users.noreply.alight.example>")
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)
# Installed with DESTDIR, so that the install sees its real prefix (/usr: alight.pc).
set(CPACK_SET_DESTDIR ON)
set(CPACK_INSTALL_PREFIX /usr)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_COMPONENTS_ALL runtime dev)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# A shlibs file for libalight.so.0, so that a package of plugins built against
# it gets "alight (>= <version>)" from its own dpkg-shlibdeps.
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS_POLICY ">=")
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME alight)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SECTION science)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_RECOMMENDS "python3-matplotlib, python3-numpy")
# The descriptions' first line is CPACK_PACKAGE_DESCRIPTION_SUMMARY (CPack adds it).
set(CPACK_DEBIAN_RUNTIME_DESCRIPTION "The alight and alight-ground programs, libalight.so, the stage and command
plugins, and the graphs, pads, cameras and DDS profiles of /usr/share/alight.")
set(CPACK_DEBIAN_DEV_PACKAGE_NAME alight-dev)
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
# What find_package(alight) and the headers need; the components' own
# dependencies (fastcdr, CLI11, Eigen, OpenCV, ...) are recommended.
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS "alight (= ${PROJECT_VERSION}), cmake (>= 3.25) | pkg-config")
set(CPACK_DEBIAN_DEV_PACKAGE_RECOMMENDS
    "fastddsgen, libfastcdr-dev, libcli11-dev, libeigen3-dev, libopencv-dev, libtinyxml2-dev, nlohmann-json3-dev, zlib1g-dev")
set(CPACK_DEBIAN_DEV_DESCRIPTION "Development files: the headers of the plugin API and of the landing core,
the CMake package (find_package(alight), alight_add_idl) and alight.pc, for
building stages and commands outside the alight tree.")
include(CPack)
