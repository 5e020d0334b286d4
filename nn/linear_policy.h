// A linear softmax policy over sparse binary features: the score of a move
// is the sum of the weights of its active features, and the policy is the
// softmax of the scores over the candidate moves. AlphaGo's fast rollout
// policy has this shape; knowing nothing of games, it sees feature ids.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace arbor::nn {

// The candidates of one position: candidate i has the feature ids
// features[offsets[i] .. offsets[i + 1]).
struct Candidates {
  std::vector<int> features;
  std::vector<int> offsets{0};

  void clear() {
    features.clear();
    offsets.assign(1, 0);
  }
  void add(std::span<const int> ids) {
    features.insert(features.end(), ids.begin(), ids.end());
    offsets.push_back(static_cast<int>(features.size()));
  }
  int size() const { return static_cast<int>(offsets.size()) - 1; }
};

class LinearPolicy {
 public:
  explicit LinearPolicy(int num_features = 0)
      : weights_(static_cast<std::size_t>(num_features), 0.0f) {}

  int num_features() const { return static_cast<int>(weights_.size()); }
  std::span<float> weights() { return weights_; }
  std::span<const float> weights() const { return weights_; }

  float score(std::span<const int> ids) const {
    float s = 0;
    for (const int f : ids) s += weights_[static_cast<std::size_t>(f)];
    return s;
  }

  // The softmax over the candidates, into probs (resized).
  void probabilities(const Candidates& c, std::vector<float>& probs) const;
  int best(const Candidates& c) const;

  // One SGD step on the log-loss of choosing `target`; returns that loss.
  double sgd_step(const Candidates& c, int target, float learning_rate);

  // A checked file: magic, the tag (what the features mean), the weights,
  // and a SHA-256 of all that; written atomically. load() throws NnError
  // on a truncated, altered or foreign file.
  void save(const std::string& path, const std::string& tag) const;
  static LinearPolicy load(const std::string& path, const std::string& tag);

 private:
  std::vector<float> weights_;
};

}  // namespace arbor::nn
