# A project outside the alight tree that uses every part of the installed SDK
# (tests/package/sdk_test.sh): the components, alight_add_idl() on IDL that
# includes the framework's, the version check, an unknown component.
cmake_minimum_required(VERSION 3.25)
project(consumer LANGUAGES CXX)
set(REQUEST_VERSION "" CACHE STRING "The alight version to ask find_package for")
set(REQUEST_COMPONENTS tap_cdr cli landing CACHE STRING "The components to ask find_package for")
find_package(alight ${REQUEST_VERSION} REQUIRED COMPONENTS ${REQUEST_COMPONENTS})

alight_add_idl(consumer_framework_idl ROOT ${alight_IDL_DIR} PACKAGES builtin_interfaces std_msgs)
alight_add_idl(consumer_idl ROOT ${CMAKE_CURRENT_SOURCE_DIR}/msg PACKAGES probe_msgs
               INCLUDE_ROOTS ${alight_IDL_DIR} LINK consumer_framework_idl)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE alight::tap_cdr alight::cli alight::landing_core consumer_idl)
