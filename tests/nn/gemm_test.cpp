// The layers' matrix products against the definition (a triple loop in
// double), for every transposition, both assignments and both scalar
// types, at sizes below and above the point where the kernels change
// strategy; a shape that does not fit is refused, and in the AddressSanitizer
// build a matrix that overruns its buffer is reported although the product
// itself runs uninstrumented.
#include <gtest/gtest.h>

#include <vector>

#include "core/rng.h"
#include "nn/buffer.h"
#include "nn/gemm.h"

namespace arbor::nn {
namespace {

template <class T>
Buffer<T> random_buffer(std::size_t n, Rng& rng) {
  Buffer<T> v(n);
  for (T& x : v) x = static_cast<T>(rng.uniform_double() * 2 - 1);
  return v;
}

// op(A)(i, j) of a row-major rows x cols matrix.
template <class T>
double at(const ConstMatrix<T>& a, int i, int j) {
  return a.transposed ? a.data[static_cast<std::size_t>(j) * a.cols + i]
                      : a.data[static_cast<std::size_t>(i) * a.cols + j];
}

template <class T>
void check_products(double tolerance) {
  Rng rng(11);
  struct Shape {
    int m, k, n;
  };
  for (const Shape sh : {Shape{1, 1, 1}, Shape{3, 5, 2}, Shape{7, 1, 9}, Shape{37, 64, 70},
                         Shape{81, 130, 3}, Shape{2, 290, 33}})
    for (const bool ta : {false, true})
      for (const bool tb : {false, true})
        for (const bool accumulate : {false, true}) {
          const auto ab = random_buffer<T>(static_cast<std::size_t>(sh.m) * sh.k, rng);
          const auto bb = random_buffer<T>(static_cast<std::size_t>(sh.k) * sh.n, rng);
          Buffer<T> c = random_buffer<T>(static_cast<std::size_t>(sh.m) * sh.n, rng);
          const Buffer<T> before = c;
          ConstMatrix<T> a{ab.data(), sh.m, sh.k}, b{bb.data(), sh.k, sh.n};
          if (ta) a = ConstMatrix<T>{ab.data(), sh.k, sh.m}.t();
          if (tb) b = ConstMatrix<T>{bb.data(), sh.n, sh.k}.t();
          const Matrix<T> cm{c.data(), sh.m, sh.n};
          if (accumulate)
            add_product(cm, a, b);
          else
            set_product(cm, a, b);
          for (int i = 0; i < sh.m; ++i)
            for (int j = 0; j < sh.n; ++j) {
              const std::size_t e = static_cast<std::size_t>(i) * sh.n + j;
              double expected = accumulate ? before[e] : 0.0;
              for (int l = 0; l < sh.k; ++l) expected += at(a, i, l) * at(b, l, j);
              ASSERT_NEAR(c[e], expected, tolerance * (1 + sh.k))
                  << sh.m << "x" << sh.k << "x" << sh.n << " ta=" << ta << " tb=" << tb
                  << " accumulate=" << accumulate << " at (" << i << ", " << j << ")";
            }
        }
}

TEST(Gemm, ProductsEqualTheDefinitionForEveryTransposition) {
  check_products<double>(1e-14);
  check_products<float>(1e-6);
}

TEST(Gemm, ShapesThatDoNotFitAreRefused) {
  const Buffer<float> a(6), b(6);
  Buffer<float> c(9);
  // 2x3 times 2x3: inner dimensions 3 and 2.
  EXPECT_DEATH(set_product<float>({c.data(), 2, 3}, {a.data(), 2, 3}, {b.data(), 2, 3}),
               "a.op_cols\\(\\) == b.op_rows\\(\\) \\(3 vs 2\\)");
  // 2x3 times (2x3)^T is 2x2, not 3x3.
  EXPECT_DEATH(add_product<float>({c.data(), 3, 3}, {a.data(), 2, 3},
                                  ConstMatrix<float>{b.data(), 2, 3}.t()),
               "c.rows == a.op_rows\\(\\) \\(3 vs 2\\)");
}

TEST(Gemm, AnOperandPastItsBufferIsReportedUnderAddressSanitizer) {
#if defined(__SANITIZE_ADDRESS__)
  // A claims 4 rows of 4 where its buffer holds 12 values (a plain vector:
  // Buffer rounds its allocations up to 64 bytes): the read of its last
  // element, in this instrumented code, finds the overrun.
  const std::vector<float> a(12), b(16);
  std::vector<float> c(16);
  EXPECT_DEATH(set_product<float>({c.data(), 4, 4}, {a.data(), 4, 4}, {b.data(), 4, 4}),
               "heap-buffer-overflow");
#else
  GTEST_SKIP() << "needs the AddressSanitizer build";
#endif
}

}  // namespace
}  // namespace arbor::nn
