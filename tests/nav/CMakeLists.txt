add_executable(nav_tests ins_test.cpp eskf_test.cpp prefilter_test.cpp)
target_link_libraries(nav_tests PRIVATE nav_algorithms landing_core GTest::gtest_main)
gtest_discover_tests(nav_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
