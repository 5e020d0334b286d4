#include "nn/mlp_impl.h"

namespace arbor::nn {

template class Mlp<float>;

}  // namespace arbor::nn
