arbor_test(cli_test cli_test.cpp ../support/process.cpp)
target_compile_definitions(cli_test PRIVATE ARBOR_BINARY="$<TARGET_FILE:arbor>")
add_dependencies(cli_test arbor)
