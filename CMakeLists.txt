cmake_minimum_required(VERSION 3.25)
project(alight VERSION 0.1.0 DESCRIPTION "Real-time data-flow framework and vision-based precision landing"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(ALIGHT_BUILD_TESTS "Build the GoogleTest suites" ON)
option(ALIGHT_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
set(ALIGHT_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
# The libFuzzer targets of fuzz/ (docs/fuzzing.md): clang only. Everything is then
# built with coverage for the fuzzer and with ASan + UBSan, and of the plugins and
# drivers only what the targets link (tests and benchmarks: off in the preset).
option(ALIGHT_BUILD_FUZZERS "Build the libFuzzer targets of fuzz/ (clang)" OFF)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

if(ALIGHT_SANITIZE)
  add_compile_options(-fsanitize=${ALIGHT_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${ALIGHT_SANITIZE})
endif()
if(ALIGHT_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ALIGHT_BUILD_FUZZERS needs clang (libFuzzer): use the preset fuzz")
  endif()
  # Every undefined behaviour aborts, so that the fuzzer keeps the input.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra -Wno-missing-field-initializers)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 false positives on std::string concatenation (GCC bug 105329).
  add_compile_options(-Wno-restrict)
endif()

# One layout for the build tree and an install prefix: executables in bin/,
# libalight.so in the library folder, plugins in <libdir>/alight/plugins/.
# The library folder is Debian's multiarch one (lib/x86_64-linux-gnu, also on
# ld.so's path under /usr/local) for any prefix, as Debian's own packages pass
# it; -DCMAKE_INSTALL_LIBDIR=... chooses another. `alight` finds its plugins
# at a path relative to its own executable that is fixed at build time from
# these folders (ALIGHT_PLUGIN_DIR_FROM_BIN), the same in the build tree and in
# an install, with no environment variable.
if(NOT DEFINED CMAKE_INSTALL_LIBDIR AND CMAKE_LIBRARY_ARCHITECTURE)
  set(CMAKE_INSTALL_LIBDIR lib/${CMAKE_LIBRARY_ARCHITECTURE} CACHE PATH "Object code libraries (LIBDIR)")
endif()
include(GNUInstallDirs)
foreach(dir BINDIR LIBDIR)
  if(IS_ABSOLUTE "${CMAKE_INSTALL_${dir}}")
    message(FATAL_ERROR "CMAKE_INSTALL_${dir} ${CMAKE_INSTALL_${dir}}: give a folder relative to the prefix "
                        "(the build tree has the install's layout, and alight finds its plugins relative to itself)")
  endif()
endforeach()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_BINDIR})
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR})
set(ALIGHT_PLUGIN_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/alight/plugins)
set(ALIGHT_PLUGIN_OUTPUT_DIR ${PROJECT_BINARY_DIR}/${ALIGHT_PLUGIN_INSTALL_DIR})
file(RELATIVE_PATH ALIGHT_PLUGIN_DIR_FROM_BIN ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_BINDIR} ${ALIGHT_PLUGIN_OUTPUT_DIR})
file(RELATIVE_PATH ALIGHT_LIBDIR_FROM_BIN ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}
     ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR})
set(CMAKE_INSTALL_RPATH "$ORIGIN/${ALIGHT_LIBDIR_FROM_BIN}")
# Everything installed is the runtime package's unless it says otherwise
# (COMPONENT dev: headers, CMake package, pkg-config file; cmake/AlightPackage.cmake).
set(CMAKE_INSTALL_DEFAULT_COMPONENT_NAME runtime)

find_package(Threads REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(AlightIdl)

# alight_add_plugin(NAME SOURCES... [LIBS...]): a plugin library NAME.so in the
# plugin folder, exporting only its descriptor; target alight_plugin_NAME unless
# TARGET says otherwise.
function(alight_add_plugin name)
  cmake_parse_arguments(P "" "OUTPUT_DIR;TARGET" "SOURCES;LIBS" ${ARGN})
  if(NOT P_TARGET)
    set(P_TARGET alight_plugin_${name})
  endif()
  add_library(${P_TARGET} MODULE ${P_SOURCES})
  if(NOT P_OUTPUT_DIR)
    set(P_OUTPUT_DIR ${ALIGHT_PLUGIN_OUTPUT_DIR})
    install(TARGETS ${P_TARGET} LIBRARY DESTINATION ${ALIGHT_PLUGIN_INSTALL_DIR})
  endif()
  set_target_properties(${P_TARGET} PROPERTIES
    OUTPUT_NAME ${name} PREFIX ""
    LIBRARY_OUTPUT_DIRECTORY ${P_OUTPUT_DIR}
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
    INSTALL_RPATH "$ORIGIN/../..")
  target_link_libraries(${P_TARGET} PRIVATE alight::framework ${P_LIBS})
endfunction()

# alight_add_tool(NAME SOURCES... [LIBS...]): a command module NAME.so of tools/
# (commands of `alight`, no stages) in the plugin folder, where `alight` finds
# its commands; target alight_tool_NAME.
function(alight_add_tool name)
  alight_add_plugin(${name} TARGET alight_tool_${name} ${ARGN})
endfunction()

add_subdirectory(framework)
add_subdirectory(landing)
add_subdirectory(plugins)
add_subdirectory(drivers)
# The commands that are programs, not stages; the fuzz build has no renderer for them.
if(NOT ALIGHT_BUILD_FUZZERS)
  add_subdirectory(tools)
endif()
add_subdirectory(ground)

if(ALIGHT_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

if(ALIGHT_BUILD_TESTS OR ALIGHT_BUILD_BENCHMARKS)
  enable_testing()
  add_subdirectory(tests)
endif()

install(DIRECTORY graphs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/alight/graphs)

include(AlightPackage)
