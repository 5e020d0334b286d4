find_package(benchmark REQUIRED)

add_executable(arbor_microbench go_playout_bench.cpp go_features_bench.cpp nn_bench.cpp)
target_link_libraries(arbor_microbench PRIVATE arbor_games arbor_engine arbor_nn benchmark::benchmark
  benchmark::benchmark_main)

# The same nn/ sources with OpenMP, for the one question of whether Eigen's
# threaded GEMM pays (bench/nn_threads_bench.cpp); the product never threads
# inside a net.
find_package(OpenMP COMPONENTS CXX)
if(OpenMP_CXX_FOUND)
  get_target_property(ARBOR_NN_SOURCES arbor_nn SOURCES)
  list(TRANSFORM ARBOR_NN_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/nn/)
  add_executable(arbor_nn_threads_bench nn_threads_bench.cpp ${ARBOR_NN_SOURCES})
  target_link_libraries(arbor_nn_threads_bench PRIVATE arbor_core Eigen3::Eigen OpenMP::OpenMP_CXX Threads::Threads)
  target_compile_definitions(arbor_nn_threads_bench PRIVATE ARBOR_NN_EIGEN_GEMM)
endif()

# The store's write rate on both backends (its PostgreSQL server is the
# tests' throwaway one, so it is built with the tests).
if(TARGET arbor_test_support)
  add_executable(arbor_store_bench store_bench.cpp)
  target_link_libraries(arbor_store_bench PRIVATE arbor_selfplay arbor_test_support)
endif()
