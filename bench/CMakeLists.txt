find_package(benchmark REQUIRED)

add_executable(arbor_microbench go_playout_bench.cpp)
target_link_libraries(arbor_microbench PRIVATE arbor_games arbor_engine benchmark::benchmark benchmark::benchmark_main)
