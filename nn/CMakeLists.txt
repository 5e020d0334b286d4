add_library(arbor_nn STATIC net_config.cpp winograd.cpp model.cpp loss.cpp optimizer.cpp training.cpp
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
# With -O2 under the sanitizers, GCC 12 also reports -Wuninitialized inside
# its own AVX-512 intrinsic headers as Eigen inlines them (the `__Y = __Y`
# idiom of GCC bug 105593, fixed in GCC 13). Only these Eigen-heavy sources.
if(ARBOR_GCC_AVX512_UNINITIALIZED_BUG)
  set_source_files_properties(model.cpp inference.cpp mlp.cpp PROPERTIES COMPILE_OPTIONS -Wno-uninitialized)
endif()
# nn/ has no polymorphic types, so UBSan's vptr check has nothing to check
# here, and on Eigen's templates it is a sixth of the sanitizer build's
# compile time. Every other UBSan check stays.
if(ARBOR_SANITIZE)
  target_compile_options(arbor_nn PRIVATE -fno-sanitize=vptr)
endif()
