#include "nn/net_config.h"

#include <sstream>

namespace arbor::nn {

const std::vector<NetPreset>& net_presets() {
  static const std::vector<NetPreset> presets{
      {"tiny", 4, 32}, {"small", 6, 64}, {"medium", 10, 128}};
  return presets;
}

NetConfig with_preset(NetConfig config, const std::string& preset) {
  std::string known;
  for (const NetPreset& p : net_presets()) {
    if (preset == p.name) {
      config.blocks = p.blocks;
      config.channels = p.channels;
      return config;
    }
    known += known.empty() ? p.name : std::string(", ") + p.name;
  }
  throw NnError("unknown net preset '" + preset + "' (known: " + known + ")");
}

namespace {
void check_range(const char* name, int value, int lo, int hi) {
  if (value < lo || value > hi) {
    std::ostringstream os;
    os << "net " << name << " " << value << " is out of range [" << lo << ", " << hi << "]";
    throw NnError(os.str());
  }
}
}  // namespace

void validate(const NetConfig& c) {
  check_range("input_planes", c.input_planes, 1, 1024);
  check_range("height", c.height, 1, 64);
  check_range("width", c.width, 1, 64);
  check_range("num_actions", c.num_actions, 1, 65536);
  check_range("blocks", c.blocks, 0, 64);
  check_range("channels", c.channels, 1, 1024);
  check_range("policy_channels", c.policy_channels, 1, 64);
  check_range("value_channels", c.value_channels, 1, 64);
  check_range("value_hidden", c.value_hidden, 1, 4096);
  check_range("aux_heads", c.aux_heads, 0, 1);
  // A period longer than the tower pools in no block: a net that claims
  // global pooling and has none is refused rather than built.
  check_range("global_pool_every", c.global_pool_every, 0, c.blocks);
}

std::string describe(const NetConfig& c) {
  std::ostringstream os;
  os << c.blocks << "x" << c.channels << " on " << c.input_planes << "x" << c.height << "x"
     << c.width << " -> " << c.num_actions << " actions";
  if (c.aux_heads) os << " + ownership and score";
  if (c.global_pool_every) os << ", global pooling every " << c.global_pool_every << " blocks";
  return os.str();
}

}  // namespace arbor::nn
