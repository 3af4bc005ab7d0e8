# Benchmarks (issue 5; docs/performance.md). Built by default, never run by ctest:
#   multinav_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
find_package(benchmark REQUIRED)
add_executable(multinav_bench multinav_bench.cpp)
target_link_libraries(multinav_bench PRIVATE multinav_studies benchmark::benchmark multinav_options)
# `cmake --build ... --target bench` builds it.
add_custom_target(bench)
add_dependencies(bench multinav_bench)
