// The residual policy-value network in training form: every layer's forward
// and backward, BatchNorm with batch statistics and running averages. The
// scalar type is a parameter so that gradient checks can run the very same
// code in double precision.
//
// Shape (AlphaGo Zero): 3x3 conv stem, `blocks` residual blocks of two 3x3
// convs, a policy head (1x1 conv, BN, ReLU, fully connected to the logits)
// and a value head (1x1 conv, BN, ReLU, FC, ReLU, FC, tanh). Convs carry no
// bias: the BatchNorm after each one has it.
//
// With config.aux_heads, two auxiliary heads (KataGo's targets): ownership
// (a 1x1 conv of the trunk to one channel, plus a bias, tanh a point) and
// score (a linear output of the value head's hidden layer).
//
// With config.global_pool_every = k, every k-th block pools the activations
// of its first convolution over the board, each channel's mean and max, and
// adds a linear map of them (blockN.gpool.weight, [channels][2 channels]) to
// every point of its second convolution's input.
//
// Inputs are [n][planes][height][width]; the heads' fully connected layers
// read their features position-major (index = position * channels + channel).
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/rng.h"
#include "nn/buffer.h"
#include "nn/net_config.h"
#include "nn/tensor.h"
#include "nn/winograd.h"

namespace arbor::nn {

inline constexpr double kBatchNormEpsilon = 1e-5;
inline constexpr double kBatchNormMomentum = 0.1;

// The auxiliary heads' outputs (or the gradients by them): ownership
// [n][area] in plane order, +1 where the mover owns the point at the game's
// end; score [n], the final area margin from the mover's view (komi
// counted) over the board's area. Empty spans: the heads are not run.
template <class T>
struct AuxSpans {
  std::span<T> ownership;
  std::span<T> score;
  bool empty() const { return ownership.empty() && score.empty(); }
};

template <class T>
class PolicyValueNet {
 public:
  // All weights zero, BatchNorm the identity; call init() for a fresh net.
  explicit PolicyValueNet(const NetConfig& config);

  // He-normal weights from the seed.
  void init(Rng& rng);

  const NetConfig& config() const { return config_; }
  std::vector<Tensor<T>>& tensors() { return tensors_; }
  const std::vector<Tensor<T>>& tensors() const { return tensors_; }
  // Throws NnError for an unknown name.
  Tensor<T>& tensor(const std::string& name);
  const Tensor<T>& tensor(const std::string& name) const;
  std::size_t parameter_count() const;

  // After writing to any tensor's values (an optimizer step, a load).
  void weights_changed();

  // logits [n][num_actions], values [n] (tanh, the mover's view). Training
  // mode normalises by the batch statistics, updates the running ones and
  // keeps what backward() needs; otherwise the running ones are used.
  // `aux` (a net with aux heads only): both spans or neither.
  void forward(std::span<const T> inputs, int n, std::span<T> logits, std::span<T> values,
               bool training, AuxSpans<T> aux = {});
  // Accumulates into every trainable tensor's grad the gradient of a loss
  // whose derivatives by the last training forward's outputs are given;
  // `daux` only if that forward ran the aux heads.
  void backward(std::span<const T> dlogits, std::span<const T> dvalues,
                AuxSpans<const T> daux = {});
  void zero_grad();

  // Freezes (or thaws) every tensor of the policy or the value head. A
  // supervised policy is trained with its value head frozen, so that the
  // head keeps its initial weights: left to the L2 term alone, Adam drives
  // them to zero within a few thousand steps, and a head of zero weights
  // cannot learn again (each layer's gradient is a product of the other
  // layers' weights).
  void freeze_policy_head(bool frozen) { freeze_prefix("policy.", frozen); }
  void freeze_value_head(bool frozen) { freeze_prefix("value.", frozen); }
  void freeze_aux_heads(bool frozen) {
    freeze_prefix("ownership.", frozen);
    freeze_prefix("score.", frozen);
  }
  // True if a weight layer of the value head is all (near) zero: the head
  // answers (all but) a constant, and training revives it slowly if at all
  // (the 9x9 SL policy's, at 1e-14 and below, did not move in 18 generations).
  bool value_head_collapsed() const;
  // Draws the value head's weights afresh as init() does, its BatchNorm the
  // identity again.
  void reinit_value_head(Rng& rng);

  // c * sum of squares of the decayed, unfrozen weights; add_l2_gradient adds
  // its gradient (2 c w) to the grads.
  double l2_penalty(double c) const;
  void add_l2_gradient(double c);

 private:
  struct Conv {
    int weight = -1;
    Conv3x3<T> forward;
    Conv3x3<T> transposed;  // its forward is the gradient by the input
  };
  struct Norm {
    int gamma = -1, beta = -1, mean = -1, var = -1;
    Buffer<T> xhat, inv_std;  // from the last training forward
  };
  struct Block {
    Conv conv1, conv2;
    Norm bn1, bn2;
    int gpool = -1;                 // the pooling map's tensor, in a pooling block
    const Buffer<T>* in = nullptr;  // the previous block's out, or the stem's
    Buffer<T> c1, r1, c2, out;      // activations of the last forward
    // A pooling block's: [n][2 channels] means then maxima of r1, the point
    // of each maximum, and r1 plus the pooled map (its second conv's input).
    Buffer<T> pooled, pooled_in;
    std::vector<int> argmax;
    const Buffer<T>& conv2_in() const { return gpool >= 0 ? pooled_in : r1; }
  };

  int add(const std::string& name, std::vector<int> shape, bool trainable, bool decay);
  void freeze_prefix(const std::string& prefix, bool frozen);
  void init_tensor(Tensor<T>& t, Rng& rng);
  Norm add_norm(const std::string& prefix, int channels);
  void reset_norm(const Norm& bn);
  Conv add_conv3(const std::string& name, int cin, int cout);
  void norm_forward(Norm& bn, const Buffer<T>& x, int rows, int channels, Buffer<T>& y,
                    bool training);
  void norm_backward(Norm& bn, Buffer<T>& dy, int rows, int channels);
  void pool_forward(Block& b, int n);
  // d (the gradient by the second conv's input) becomes the gradient by r1.
  void pool_backward(Block& b, Buffer<T>& d, int n);

  NetConfig config_;
  std::vector<Tensor<T>> tensors_;
  Conv stem_;
  Norm stem_bn_;
  std::vector<Block> blocks_;
  int policy_conv_ = -1, policy_fc_w_ = -1, policy_fc_b_ = -1;
  int value_conv_ = -1, value_fc1_w_ = -1, value_fc1_b_ = -1, value_fc2_w_ = -1, value_fc2_b_ = -1;
  Norm policy_bn_, value_bn_;
  int ownership_w_ = -1, ownership_b_ = -1, score_w_ = -1, score_b_ = -1;

  // The last forward's batch and activations.
  int n_ = 0;
  Buffer<T> x0_, c0_, a0_;
  Buffer<T> pc_, pr_, vc_, vr_, vh_, v_;
  Buffer<T> own_;  // the ownership head's tanh outputs [n * area]
  bool aux_ran_ = false;
  // Gradient buffers, kept so that a training step allocates nothing.
  Buffer<T> dtrunk_, d1_, d2_, dpre_, dh_, dvr_, dpr_, down_, dbias_, dpooled_;
};

// The same net with aux heads, drawn afresh from `rng`, beside every tensor
// of `net` copied: a run adds the auxiliary targets to a trained net.
template <class T>
std::unique_ptr<PolicyValueNet<T>> with_aux_heads(const PolicyValueNet<T>& net, Rng& rng);

// The same net with global pooling every `every` blocks, each pooling map
// zero (so its outputs are the net's own until training moves them), beside
// every tensor of `net` copied: a run adds global pooling to a trained net.
// The new tensors come after the old ones in tensors().
template <class T>
std::unique_ptr<PolicyValueNet<T>> with_global_pooling(const PolicyValueNet<T>& net, int every);

// The same net reading `planes` input planes (more than it reads now): the
// stem's weights on its first planes copied, zero on the new ones (so its
// outputs are the net's own for any values there until training moves
// them), every other tensor copied. A net grows into a feature set that
// keeps its planes first and adds others.
template <class T>
std::unique_ptr<PolicyValueNet<T>> with_input_planes(const PolicyValueNet<T>& net, int planes);

extern template class PolicyValueNet<float>;
extern template class PolicyValueNet<double>;

}  // namespace arbor::nn
