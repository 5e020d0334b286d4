configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/arbor_version.h @ONLY)

# The flags and config-file keys of every subcommand, bound once (and fuzzed
# on their own: tests/fuzz/toml_config.cpp).
add_library(arbor_cli_options STATIC options.cpp search_options.cpp engine_options.cpp)
target_link_libraries(arbor_cli_options PUBLIC arbor_engine arbor_selfplay CLI11::CLI11
  tomlplusplus::tomlplusplus)

# Everything but main(), so tests can call the subcommands' workloads.
add_library(arbor_cli_lib STATIC shipped_models.cpp play.cpp duel.cpp game_players.cpp gtp_command.cpp gomocup_command.cpp match.cpp stratego_match.cpp stratego_belief.cpp
  bench.cpp bench_search.cpp bench_nn.cpp nn_command.cpp store_command.cpp zero.cpp report.cpp rl_command.cpp rl_board_experiments.cpp
  alphago/run.cpp alphago/expert_data.cpp alphago/sl_train.cpp alphago/rollout_train.cpp
  alphago/rl_policy.cpp alphago/value_net.cpp)
target_include_directories(arbor_cli_lib PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
# Where engines find the shipped nets when ARBOR_MODELS_DIR is not set.
target_compile_definitions(arbor_cli_lib PRIVATE ARBOR_MODELS_DIR="${PROJECT_SOURCE_DIR}/models")
target_link_libraries(arbor_cli_lib PUBLIC arbor_cli_options arbor_engine arbor_nn arbor_selfplay arbor_gtp arbor_rl arbor_games SQLite::SQLite3 CLI11::CLI11
  tomlplusplus::tomlplusplus)

add_executable(arbor main.cpp)
target_include_directories(arbor PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(arbor PRIVATE arbor_cli_lib)

# The same binary under the name Gomocup managers look for.
add_custom_command(TARGET arbor POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy $<TARGET_FILE:arbor> $<TARGET_FILE_DIR:arbor>/pbrain-arbor)
