find_package(benchmark REQUIRED)

# bench_framework: cost of the runtime itself (docs/performance.md).
add_executable(bench_framework bench_framework.cpp)
target_compile_definitions(bench_framework PRIVATE ${ALIGHT_TEST_DEFINITIONS})
target_link_libraries(bench_framework PRIVATE alight_framework nlohmann_json::nlohmann_json benchmark::benchmark)
add_dependencies(bench_framework alight_plugin_testkit)
