// A named parameter tensor with its gradient: the unit optimizers and weight
// files work on, shared by the residual net and the MLPs.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "nn/buffer.h"

namespace arbor::nn {

template <class T>
struct Tensor {
  std::string name;
  std::vector<int> shape;
  Buffer<T> value;
  Buffer<T> grad;      // empty for buffers (BatchNorm running statistics)
  bool decay = false;  // takes part in the L2 term
  // Left exactly as it is by a training step: no update, no L2, no decay, no
  // running statistics (the head of a loss term weighted 0).
  bool frozen = false;

  bool trainable() const { return !grad.empty(); }
  std::size_t size() const { return value.size(); }
};

// Copies `from` (of shape from_shape) into `to` (of shape to_shape, its
// other values left as they are) where to_shape is from_shape or that shape
// widened in its second dimension (a conv's input channels): each row along
// the first dimension lands at the start of its wider row. False (nothing
// copied) for any other pair of shapes.
template <class T>
bool embed_rows(const Buffer<T>& from, const std::vector<int>& from_shape, Buffer<T>& to,
                const std::vector<int>& to_shape) {
  if (from_shape == to_shape) {
    to = from;
    return true;
  }
  if (from_shape.size() < 2 || from_shape.size() != to_shape.size() ||
      from_shape[0] != to_shape[0] || from_shape[1] > to_shape[1] ||
      !std::equal(from_shape.begin() + 2, from_shape.end(), to_shape.begin() + 2))
    return false;
  const std::size_t rows = static_cast<std::size_t>(from_shape[0]);
  const std::size_t in = from.size() / rows, out = to.size() / rows;
  for (std::size_t r = 0; r < rows; ++r)
    std::copy_n(from.begin() + static_cast<std::ptrdiff_t>(r * in), in,
                to.begin() + static_cast<std::ptrdiff_t>(r * out));
  return true;
}

}  // namespace arbor::nn
