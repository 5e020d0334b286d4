// The architecture of a policy-value network: what it reads (planes of a
// board shape), what it answers (one logit per action and a value), and its
// size. Nothing here knows which game the planes came from.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace arbor::nn {

// Every failure to build, load or save a network: a message for the user.
class NnError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct NetConfig {
  int input_planes = 0;
  int height = 0;
  int width = 0;
  int num_actions = 0;
  int blocks = 4;
  int channels = 32;
  int policy_channels = 2;
  int value_channels = 1;
  int value_hidden = 64;
  // 1: the auxiliary heads beside policy and value, trained on the final
  // position of games that end on the board: ownership (a tanh a point) and
  // score (the final margin). 0: none (every net before them).
  int aux_heads = 0;
  // k > 0: every k-th residual block (blocks k-1, 2k-1, ...) pools its first
  // convolution's activations over the board (each channel's mean and max)
  // and adds a linear map of them to every point before its second
  // convolution (KataGo's global pooling), so that whole-board facts (who
  // leads, a ko, the komi) reach every point. 0: none.
  int global_pool_every = 0;

  bool global_pool_block(int block) const {
    return global_pool_every > 0 && block % global_pool_every == global_pool_every - 1;
  }

  int area() const { return height * width; }
  int input_size() const { return input_planes * area(); }
  friend bool operator==(const NetConfig&, const NetConfig&) = default;
};

// Presets for the trunk: tiny 4x32, small 6x64, medium 10x128.
struct NetPreset {
  const char* name;
  int blocks;
  int channels;
};
const std::vector<NetPreset>& net_presets();
// Throws NnError naming the known presets.
NetConfig with_preset(NetConfig config, const std::string& preset);

// Throws NnError naming the first field out of its range.
void validate(const NetConfig& config);
std::string describe(const NetConfig& config);

}  // namespace arbor::nn
