arbor_test(gtp_sgf_test sgf_test.cpp ../support/process.cpp)
target_link_libraries(gtp_sgf_test PRIVATE arbor_gtp)
