find_package(benchmark REQUIRED)
add_executable(fapkit_bench fap_io_bench.cpp)
target_link_libraries(fapkit_bench PRIVATE fapkit::fap benchmark::benchmark_main)
