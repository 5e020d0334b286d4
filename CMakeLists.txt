cmake_minimum_required(VERSION 3.25)
project(arbor VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ARBOR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ARBOR_TSAN "Build with ThreadSanitizer (for the multi-threaded tests)" OFF)
# On by default: the network's convolutions are several times faster with the
# host's vector units (AVX2/AVX-512) than with the baseline x86-64 SSE2.
option(ARBOR_NATIVE "Optimise for the build machine's CPU (-march=native)" ON)
option(ARBOR_TESTS "Build the GoogleTest suites" ON)
option(ARBOR_BENCH "Build the Google Benchmark micro-benchmarks" ON)
# The libFuzzer targets of tests/fuzz, every module built with the fuzzer's
# coverage and ASan + UBSan (clang only; tools/fuzz configures it).
option(ARBOR_FUZZ "Build the libFuzzer targets (clang)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
# scripts/test turns warnings into errors, so that none lands unseen; a
# plain build keeps them warnings (another compiler may warn of more).
option(ARBOR_WERROR "Treat warnings as errors" OFF)
if(ARBOR_WERROR)
  add_compile_options(-Werror)
endif()
# No fused multiply-add unless the source asks for it: GCC contracts a * b + c
# into one FMA at -O2 and above only, so the search's floating point (and the
# trees, games and bench signature built on it) would differ between the
# optimised and the sanitizer builds. nn/ opts back in for its kernels.
add_compile_options(-ffp-contract=off)
# GCC 12 reports -Wrestrict inside libstdc++ for ordinary std::string
# concatenation at -O2 and above (GCC bug 105329, fixed in GCC 13).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(ARBOR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(ARBOR_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ARBOR_FUZZ needs clang (CXX=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(ARBOR_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()
if(ARBOR_NATIVE)
  add_compile_options(-march=native)
  # GCC 12's own AVX-512 intrinsic headers trip -Wmaybe-uninitialized when
  # Eigen inlines them (GCC bug 105593, fixed in GCC 13).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    add_compile_options(-Wno-maybe-uninitialized)
    # The same bug's -Wuninitialized, for the sources that inline Eigen with
    # optimisation on: they set it off one by one.
    set(ARBOR_GCC_AVX512_UNINITIALIZED_BUG ON)
  endif()
endif()

find_package(Threads REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(tomlplusplus CONFIG REQUIRED)
find_package(SQLite3 REQUIRED)
# The fleet store's client library (libpq-dev); its server is only for tests.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBPQ REQUIRED IMPORTED_TARGET libpq)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# The revision is read at configure time; `arbor version` prints it.
execute_process(
  COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  OUTPUT_VARIABLE ARBOR_GIT_REVISION
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT ARBOR_GIT_REVISION)
  set(ARBOR_GIT_REVISION "unknown")
endif()

# One target per module, linked downwards only (DESIGN.md).
add_subdirectory(core)
add_subdirectory(games)
add_subdirectory(nn)
add_subdirectory(engine)
add_subdirectory(selfplay)
add_subdirectory(gtp)
add_subdirectory(rl)
add_subdirectory(cli)

if(ARBOR_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ARBOR_TESTS OR ARBOR_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(ARBOR_BENCH)
  add_subdirectory(bench)
endif()

# `cmake --build B --target format` rewrites the sources in place;
# `format-check` fails on any difference (scripts/test runs it).
file(GLOB_RECURSE ARBOR_FORMAT_SOURCES CONFIGURE_DEPENDS
  ${CMAKE_SOURCE_DIR}/core/*.[ch]pp ${CMAKE_SOURCE_DIR}/core/*.h
  ${CMAKE_SOURCE_DIR}/games/*.[ch]pp ${CMAKE_SOURCE_DIR}/games/*.h
  ${CMAKE_SOURCE_DIR}/engine/*.[ch]pp ${CMAKE_SOURCE_DIR}/engine/*.h
  ${CMAKE_SOURCE_DIR}/nn/*.[ch]pp ${CMAKE_SOURCE_DIR}/nn/*.h
  ${CMAKE_SOURCE_DIR}/selfplay/*.[ch]pp ${CMAKE_SOURCE_DIR}/selfplay/*.h
  ${CMAKE_SOURCE_DIR}/gtp/*.[ch]pp ${CMAKE_SOURCE_DIR}/gtp/*.h
  ${CMAKE_SOURCE_DIR}/rl/*.[ch]pp ${CMAKE_SOURCE_DIR}/rl/*.h
  ${CMAKE_SOURCE_DIR}/cli/*.[ch]pp ${CMAKE_SOURCE_DIR}/cli/*.h
  ${CMAKE_SOURCE_DIR}/tests/*.[ch]pp ${CMAKE_SOURCE_DIR}/tests/*.h
  ${CMAKE_SOURCE_DIR}/bench/*.[ch]pp ${CMAKE_SOURCE_DIR}/bench/*.h)
find_program(CLANG_FORMAT clang-format)
if(CLANG_FORMAT)
  add_custom_target(format COMMAND ${CLANG_FORMAT} -i ${ARBOR_FORMAT_SOURCES} COMMENT "clang-format -i")
  add_custom_target(format-check COMMAND ${CLANG_FORMAT} --dry-run --Werror ${ARBOR_FORMAT_SOURCES}
    COMMENT "clang-format --dry-run --Werror")
endif()
