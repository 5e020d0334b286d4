// Products of dense, contiguous, row-major matrices: C = A B or C += A B,
// either factor possibly transposed. Every layer of nn/ multiplies through
// these two functions, so Eigen's matrix-product kernels are compiled in
// one source (nn/gemm.cpp) rather than in each layer's. The sanitizer
// builds leave that source uninstrumented (instrumented, its kernels take
// ten times longer to compile and are not Arbor's code); the checks below
// run in the caller's instrumented code instead: the shapes agree, and
// each operand's first and last element is read, so a matrix that overruns
// its buffer is still reported where it is passed.
#pragma once

#include <cstddef>

#include "core/check.h"
#include "nn/buffer.h"

namespace arbor::nn {

// A matrix as stored: `rows` x `cols`, row-major, contiguous. t() is the
// same storage read as its transpose.
template <class T>
struct ConstMatrix {
  const T* data;
  int rows;
  int cols;
  bool transposed = false;

  ConstMatrix t() const { return {data, rows, cols, !transposed}; }
  int op_rows() const { return transposed ? cols : rows; }
  int op_cols() const { return transposed ? rows : cols; }
};

template <class T>
struct Matrix {
  T* data;
  int rows;
  int cols;
};

namespace gemm_detail {

template <class T>
void product(Matrix<T> c, ConstMatrix<T> a, ConstMatrix<T> b, bool accumulate);

template <class T>
void checked_product(Matrix<T> c, ConstMatrix<T> a, ConstMatrix<T> b, bool accumulate) {
  ARBOR_CHECK_EQ(a.op_cols(), b.op_rows());
  ARBOR_CHECK_EQ(c.rows, a.op_rows());
  ARBOR_CHECK_EQ(c.cols, b.op_cols());
  touch_ends(a.data, static_cast<std::size_t>(a.rows) * a.cols);
  touch_ends(b.data, static_cast<std::size_t>(b.rows) * b.cols);
  touch_ends<T>(c.data, static_cast<std::size_t>(c.rows) * c.cols);
  product(c, a, b, accumulate);
}

}  // namespace gemm_detail

// C = A B.
template <class T>
void set_product(Matrix<T> c, ConstMatrix<T> a, ConstMatrix<T> b) {
  gemm_detail::checked_product(c, a, b, false);
}

// C += A B.
template <class T>
void add_product(Matrix<T> c, ConstMatrix<T> a, ConstMatrix<T> b) {
  gemm_detail::checked_product(c, a, b, true);
}

}  // namespace arbor::nn
