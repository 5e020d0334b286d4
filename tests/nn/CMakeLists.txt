arbor_test(nn_layers_test gemm_test.cpp winograd_test.cpp gradient_test.cpp mlp_test.cpp)
target_link_libraries(nn_layers_test PRIVATE arbor_nn Eigen3::Eigen)
# The sanitizer build's arbor_nn has its Winograd kernels uninstrumented
# (nn/CMakeLists.txt); this suite links its own instrumented copy, whose
# definitions the linker takes before the library's, so the kernels' every
# read and write is checked on the shapes the suite tries.
if(ARBOR_SANITIZE)
  target_sources(nn_layers_test PRIVATE ${PROJECT_SOURCE_DIR}/nn/winograd.cpp)
  set_source_files_properties(${PROJECT_SOURCE_DIR}/nn/winograd.cpp PROPERTIES
    SKIP_PRECOMPILE_HEADERS ON)
endif()
arbor_test(nn_training_test SLOW training_test.cpp weight_file_test.cpp linear_policy_test.cpp)
target_link_libraries(nn_training_test PRIVATE arbor_nn arbor_games)
arbor_test(nn_search_test search_test.cpp)
target_link_libraries(nn_search_test PRIVATE arbor_nn arbor_engine)
