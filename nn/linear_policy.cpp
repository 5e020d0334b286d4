#include "nn/linear_policy.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/check.h"
#include "core/sha256.h"
#include "nn/net_config.h"

namespace arbor::nn {

namespace {
constexpr std::string_view kMagic = "ARBLIN01";

void put_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
std::uint32_t get_u32(std::string_view in, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i)
    v |=
        static_cast<std::uint32_t>(static_cast<unsigned char>(in[at + static_cast<std::size_t>(i)]))
        << (8 * i);
  return v;
}
}  // namespace

void LinearPolicy::probabilities(const Candidates& c, std::vector<float>& probs) const {
  const int n = c.size();
  probs.resize(static_cast<std::size_t>(n));
  float top = -INFINITY;
  for (int i = 0; i < n; ++i) {
    probs[static_cast<std::size_t>(i)] =
        score(std::span(c.features)
                  .subspan(static_cast<std::size_t>(c.offsets[i]),
                           static_cast<std::size_t>(c.offsets[i + 1] - c.offsets[i])));
    top = std::max(top, probs[static_cast<std::size_t>(i)]);
  }
  float sum = 0;
  for (float& p : probs) sum += (p = std::exp(p - top));
  for (float& p : probs) p /= sum;
}

int LinearPolicy::best(const Candidates& c) const {
  int best = -1;
  float top = -INFINITY;
  for (int i = 0; i < c.size(); ++i) {
    const float s = score(std::span(c.features)
                              .subspan(static_cast<std::size_t>(c.offsets[i]),
                                       static_cast<std::size_t>(c.offsets[i + 1] - c.offsets[i])));
    if (s > top) {
      top = s;
      best = i;
    }
  }
  return best;
}

double LinearPolicy::sgd_step(const Candidates& c, int target, float learning_rate) {
  ARBOR_CHECK(target >= 0 && target < c.size());
  thread_local std::vector<float> probs;
  probabilities(c, probs);
  // d(-log p_target)/d score_i = p_i - [i == target], shared by the
  // candidate's features.
  for (int i = 0; i < c.size(); ++i) {
    const float g = probs[static_cast<std::size_t>(i)] - (i == target ? 1.0f : 0.0f);
    for (int k = c.offsets[i]; k < c.offsets[i + 1]; ++k)
      weights_[static_cast<std::size_t>(c.features[static_cast<std::size_t>(k)])] -=
          learning_rate * g;
  }
  return -std::log(std::max(probs[static_cast<std::size_t>(target)], 1e-30f));
}

void LinearPolicy::save(const std::string& path, const std::string& tag) const {
  std::string out(kMagic);
  put_u32(out, static_cast<std::uint32_t>(tag.size()));
  out += tag;
  put_u32(out, static_cast<std::uint32_t>(weights_.size()));
  for (const float w : weights_) put_u32(out, std::bit_cast<std::uint32_t>(w));
  out += sha256_hex(out);
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    f.write(out.data(), static_cast<std::streamsize>(out.size()));
    if (!f.flush()) throw NnError(path + ": cannot write the rollout policy");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec)
    throw NnError(path + ": cannot rename the written file into place (" + ec.message() + ")");
}

LinearPolicy LinearPolicy::load(const std::string& path, const std::string& tag) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw NnError(path + ": cannot open the rollout policy");
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string data = ss.str();
  constexpr std::size_t kDigest = 64;
  if (data.size() < kMagic.size() + 8 + kDigest || data.compare(0, kMagic.size(), kMagic) != 0)
    throw NnError(path + ": not a rollout policy file (bad magic or too short)");
  const std::string_view body(data.data(), data.size() - kDigest);
  if (sha256_hex(body) != data.substr(data.size() - kDigest))
    throw NnError(path + ": the file is damaged (checksum mismatch)");
  std::size_t at = kMagic.size();
  const std::uint32_t tag_size = get_u32(body, at);
  at += 4;
  if (at + tag_size + 4 > body.size()) throw NnError(path + ": the file is truncated");
  const std::string file_tag(body.substr(at, tag_size));
  at += tag_size;
  if (file_tag != tag)
    throw NnError(path + ": a rollout policy for '" + file_tag + "', not '" + tag + "'");
  const std::uint32_t n = get_u32(body, at);
  at += 4;
  if (at + 4ull * n != body.size())
    throw NnError(path + ": the weight count does not match the file");
  LinearPolicy p(static_cast<int>(n));
  for (std::uint32_t i = 0; i < n; ++i, at += 4)
    p.weights_[i] = std::bit_cast<float>(get_u32(body, at));
  return p;
}

}  // namespace arbor::nn
