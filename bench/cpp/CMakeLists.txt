find_package(benchmark REQUIRED)
add_executable(fracpp_bench EXCLUDE_FROM_ALL core_bench.cpp bench_mpc.cpp)
target_link_libraries(fracpp_bench PRIVATE fracpp fracpp_warnings benchmark::benchmark)
