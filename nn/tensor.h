// A named parameter tensor with its gradient: the unit optimizers and weight
// files work on, shared by the residual net and the MLPs.
#pragma once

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

}  // namespace arbor::nn
