add_library(arbor_nn STATIC net_config.cpp gemm.cpp winograd.cpp model.cpp loss.cpp optimizer.cpp training.cpp
  inference.cpp weight_file.cpp mlp.cpp linear_policy.cpp)
target_link_libraries(arbor_nn PUBLIC arbor_core PRIVATE Eigen3::Eigen)
# The convolution kernels are written for the compiler to vectorise into
# FMAs; their results are checked to a tolerance, not bit for bit.
target_compile_options(arbor_nn PRIVATE -ffp-contract=fast)
# Eigen unoptimised is two orders of magnitude slower; the debug and
# sanitizer builds still check this code (bounds, UB), just optimised.
# Line tables (-g1) are what sanitizer reports need; full debug information
# on Eigen's inlined templates doubles these sources' compile time.
target_compile_options(arbor_nn PRIVATE "$<$<CONFIG:Debug>:-O2;-g1>")
# nn/ has no polymorphic types, so UBSan's vptr check has nothing to check
# here, and on Eigen's templates it is a sixth of the sanitizer build's
# compile time. Every other UBSan check stays.
if(ARBOR_SANITIZE)
  target_compile_options(arbor_nn PRIVATE -fno-sanitize=vptr)
endif()
# Eigen's matrix-product kernels, instantiated in gemm.cpp alone, are left
# uninstrumented by the sanitizers: instrumented they were most of the
# sanitizer builds' compile time (over a minute a source that multiplied),
# and nn/gemm.h checks every operand's shape and bounds in the caller's
# instrumented code before the product runs.
set(ARBOR_GEMM_OPTIONS "")
if(ARBOR_SANITIZE OR ARBOR_TSAN OR ARBOR_FUZZ)
  list(APPEND ARBOR_GEMM_OPTIONS -fno-sanitize=all)
endif()
# Optimised, GCC 12 also reports -Wuninitialized inside its own AVX-512
# intrinsic headers as Eigen's kernels inline them (the `__Y = __Y` idiom of
# GCC bug 105593, fixed in GCC 13).
if(ARBOR_GCC_AVX512_UNINITIALIZED_BUG)
  list(APPEND ARBOR_GEMM_OPTIONS -Wno-uninitialized)
endif()
set_source_files_properties(gemm.cpp PROPERTIES COMPILE_OPTIONS "${ARBOR_GEMM_OPTIONS}")
# The Winograd convolution kernels too, in the AddressSanitizer build alone:
# instrumented they ran eight times slower, most of that build's test time
# going to the nets' forward passes. Conv3x3's inline entries read each
# buffer's ends in the caller's instrumented code, and the kernels' own test
# (tests/nn, nn_layers_test) compiles an instrumented copy of this source.
if(ARBOR_SANITIZE)
  set_source_files_properties(winograd.cpp PROPERTIES COMPILE_OPTIONS -fno-sanitize=all)
endif()
