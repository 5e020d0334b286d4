# Coverage-guided fuzz targets, one parser or protocol each. With
# ARBOR_FUZZ (clang) each links libFuzzer: tools/fuzz TARGET SECONDS runs
# one. Otherwise each links a replay main, and ctest runs the checked-in
# corpus (seeds and every crash found) through it in every build.
set(ARBOR_FUZZ_TARGETS gtp_session gomocup_session sgf weight_file toml_config store_file)
foreach(target IN LISTS ARBOR_FUZZ_TARGETS)
  if(ARBOR_FUZZ)
    add_executable(fuzz_${target} ${target}.cpp)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${target} ${target}.cpp replay_main.cpp)
    add_test(NAME Fuzz.${target}.ReplaysItsCorpus
             COMMAND fuzz_${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  endif()
endforeach()
target_link_libraries(fuzz_gtp_session PRIVATE arbor_gtp)
target_link_libraries(fuzz_gomocup_session PRIVATE arbor_gtp)
target_link_libraries(fuzz_sgf PRIVATE arbor_gtp)
target_link_libraries(fuzz_weight_file PRIVATE arbor_nn)
target_link_libraries(fuzz_toml_config PRIVATE arbor_cli_options)
target_link_libraries(fuzz_store_file PRIVATE arbor_selfplay)
