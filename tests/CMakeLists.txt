find_package(GTest REQUIRED)
include(GoogleTest)

# arbor_test(name [SLOW] sources...). A fresh build has no timings for
# ctest to schedule by, so SLOW suites (tens of seconds a test under the
# sanitizers) are given a high cost: started first, they do not run alone
# at the end while the other core idles.
function(arbor_test name)
  cmake_parse_arguments(PARSE_ARGV 1 ARG "SLOW" "" "")
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE arbor_test_support GTest::gtest GTest::gtest_main)
  target_precompile_headers(${name} REUSE_FROM arbor_test_support)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  set(cost 1)
  if(ARG_SLOW)
    set(cost 1000)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES COST ${cost})
endfunction()

# What several suites share, compiled once. It also holds GoogleTest's
# precompiled header, which every suite reuses: parsing the header is up to
# a third of a small suite's compile time.
add_library(arbor_test_support STATIC support/process.cpp support/postgres_server.cpp)
target_include_directories(arbor_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(arbor_test_support PRIVATE GTest::gtest PUBLIC PkgConfig::LIBPQ)
target_precompile_headers(arbor_test_support PRIVATE <gtest/gtest.h>)

add_subdirectory(core)
add_subdirectory(games)
add_subdirectory(nn)
add_subdirectory(engine)
add_subdirectory(selfplay)
add_subdirectory(gtp)
add_subdirectory(rl)
add_subdirectory(cli)

# The tools/ scripts' own checks.
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME Tools.TournamentEloSelftest COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/tournament --selftest)
add_test(NAME Tools.TournamentResumesPairsPlayedAtOnce
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/tools/tournament_resume.sh)
set_tests_properties(Tools.TournamentResumesPairsPlayedAtOnce PROPERTIES
  ENVIRONMENT "ARBOR=$<TARGET_FILE:arbor>")
add_test(NAME Tools.StrengthCheckOnATinyBudget
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/tools/strength_tiny.sh)
set_tests_properties(Tools.StrengthCheckOnATinyBudget PROPERTIES
  ENVIRONMENT "ARBOR=$<TARGET_FILE:arbor>")
add_test(NAME Tools.GomokuStrengthCheckOnATinyBudget
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/tools/gomoku_strength_tiny.sh)
set_tests_properties(Tools.GomokuStrengthCheckOnATinyBudget PROPERTIES
  ENVIRONMENT "ARBOR=$<TARGET_FILE:arbor>")
add_test(NAME Tools.Gomoku15NetFromABrainsGamesOnATinyBudget
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/tools/gomoku_15x15_tiny.sh)
set_tests_properties(Tools.Gomoku15NetFromABrainsGamesOnATinyBudget PROPERTIES
  ENVIRONMENT "ARBOR=$<TARGET_FILE:arbor>" PASS_REGULAR_EXPRESSION "gomoku 15x15 tiny: passed")
# The kill-soak's short version: ten SIGKILLs of the loop, then the store's checks.
add_test(NAME Tools.SoakOfTenKillsLeavesAWholeStore
         COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/soak --kills 10 --generations 4
                 --arbor $<TARGET_FILE:arbor>)
set_tests_properties(Tools.SoakOfTenKillsLeavesAWholeStore PROPERTIES
  PASS_REGULAR_EXPRESSION "soak: every check passed")
# Stratego's learning pipeline at a tiny size: stored games, a trained net,
# the ladder's learned rung.
add_test(NAME Tools.StrategoLearnedRungOnATinyBudget
         COMMAND bash ${PROJECT_SOURCE_DIR}/tests/tools/stratego_learned_tiny.sh)
set_tests_properties(Tools.StrategoLearnedRungOnATinyBudget PROPERTIES
  ENVIRONMENT "ARBOR=$<TARGET_FILE:arbor>" PASS_REGULAR_EXPRESSION "stratego learned tiny: passed")
# A tiny ladder: the script runs every rung and reads every score line.
add_test(NAME Tools.StrategoLadderReadsEveryRung
         COMMAND bash ${PROJECT_SOURCE_DIR}/tools/stratego_ladder 4 30 uniform)
set_tests_properties(Tools.StrategoLadderReadsEveryRung PROPERTIES
  ENVIRONMENT "ARBOR=$<TARGET_FILE:arbor>"
  PASS_REGULAR_EXPRESSION "b \\(random\\).*70%.*b \\(greedy\\).*70%.*b \\(pimc\\).*70%.*b \\(greedy\\).*for reference.*a \\(oracle\\).*the bound")
# The scripts that run whole pipelines take tens of seconds under the
# sanitizers: like the SLOW suites, they start first.
set_tests_properties(Tools.TournamentResumesPairsPlayedAtOnce Tools.StrengthCheckOnATinyBudget
  Tools.GomokuStrengthCheckOnATinyBudget Tools.Gomoku15NetFromABrainsGamesOnATinyBudget
  Tools.SoakOfTenKillsLeavesAWholeStore
  Tools.StrategoLearnedRungOnATinyBudget Tools.StrategoLadderReadsEveryRung PROPERTIES COST 1000)
