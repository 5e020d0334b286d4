#include "nn/gemm.h"

#include <Eigen/Core>

namespace arbor::nn::gemm_detail {
namespace {

template <class T>
using RowMatrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

template <class T, class A, class B>
void assign(Eigen::Map<RowMatrix<T>>& out, const A& a, const B& b, bool accumulate) {
  if (accumulate)
    out.noalias() += a * b;
  else
    out.noalias() = a * b;
}

}  // namespace

template <class T>
void product(Matrix<T> c, ConstMatrix<T> a, ConstMatrix<T> b, bool accumulate) {
  Eigen::Map<RowMatrix<T>> out(c.data, c.rows, c.cols);
  const Eigen::Map<const RowMatrix<T>> am(a.data, a.rows, a.cols), bm(b.data, b.rows, b.cols);
  if (!a.transposed && !b.transposed)
    assign(out, am, bm, accumulate);
  else if (!a.transposed)
    assign(out, am, bm.transpose(), accumulate);
  else if (!b.transposed)
    assign(out, am.transpose(), bm, accumulate);
  else
    assign(out, am.transpose(), bm.transpose(), accumulate);
}

template void product<float>(Matrix<float>, ConstMatrix<float>, ConstMatrix<float>, bool);
template void product<double>(Matrix<double>, ConstMatrix<double>, ConstMatrix<double>, bool);

}  // namespace arbor::nn::gemm_detail
