// The weight file: a network's architecture, its tensors and, optionally,
// the optimizer state that lets training resume exactly.
//
// Layout (all integers and floats little-endian):
//   "ARBORNN\0", u32 format version, u64 file size,
//   u32 field count + that many u32 architecture fields (NetConfig order;
//     9 for a net without aux heads or global pooling, 10 with the
//     aux_heads field, 11 with global_pool_every after it),
//   u32 length + bytes of the tag (what the planes mean, e.g. "go 9x9 17"),
//   u32 tensor count, then per tensor: u32 name length, name, u32 rank,
//     rank x u32 dimensions, float32 values,
//   u32 optimizer flag; if 1: u32 kind, u64 steps, 6 f64 hyperparameters,
//     u32 moments per tensor, then per moment: u64 count + float32 values,
//   u32 CRC-32 of everything before it.
// Every size is checked against the declared architecture before use.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "nn/model.h"
#include "nn/optimizer.h"

namespace arbor::nn {

inline constexpr std::uint32_t kWeightFormatVersion = 1;

struct SavedOptimizer {
  OptimizerConfig config;
  long steps = 0;
  std::vector<Buffer<float>> state;
};

struct LoadedNet {
  std::string tag;
  std::unique_ptr<PolicyValueNet<float>> net;
  std::optional<SavedOptimizer> optimizer;

  // An optimizer with `config` (its schedule, its rates) that continues from
  // the saved moments and step count. Throws NnError if the file carried no
  // state or state of another kind.
  Optimizer restore_optimizer(const OptimizerConfig& config) const;
  // The saved optimizer (its own config) for `grown`, a net grown from this
  // one (with_input_planes, with_global_pooling): every tensor's moments
  // as they were, a widened stem's on its old planes, zero for what is new.
  // Throws NnError without saved state or for a net not grown from this.
  Optimizer restore_optimizer_for(const PolicyValueNet<float>& grown) const;
};

// Writes atomically (a temporary file renamed over the target), so a crash
// never leaves a half-written file under the final name. Throws NnError.
void save_net(const std::string& path, const PolicyValueNet<float>& net, const std::string& tag,
              const Optimizer* optimizer = nullptr);
std::string serialize_net(const PolicyValueNet<float>& net, const std::string& tag,
                          const Optimizer* optimizer = nullptr);

// Throws NnError naming the file and what is wrong with it.
LoadedNet load_net(const std::string& path);
LoadedNet parse_net(const std::string& bytes, const std::string& source);

// Throws NnError unless the net reads `planes` x `height` x `width`, answers
// `actions` logits and was saved with `tag`: a file for another game or
// another feature set is refused, not misread.
void check_compatible(const LoadedNet& loaded, const std::string& source, int planes, int height,
                      int width, int actions, const std::string& tag);

}  // namespace arbor::nn
