#include "rl/agents/deep.h"

#include <algorithm>

namespace arbor::rl {

long LearningCurve::first_eval_at(double threshold) const {
  for (std::size_t i = 0; i < eval_step.size(); ++i)
    if (eval_mean[i] >= threshold) return eval_step[i];
  return -1;
}

void softmax(std::span<const float> logits, std::span<float> probs) {
  const float top = *std::max_element(logits.begin(), logits.end());
  float sum = 0;
  for (std::size_t i = 0; i < logits.size(); ++i) sum += probs[i] = std::exp(logits[i] - top);
  for (float& p : probs) p /= sum;
}

int sample_categorical(std::span<const float> probs, Rng& rng) {
  double u = rng.uniform_double();
  for (std::size_t i = 0; i + 1 < probs.size(); ++i) {
    u -= probs[i];
    if (u < 0) return static_cast<int>(i);
  }
  return static_cast<int>(probs.size()) - 1;
}

int argmax(std::span<const float> values) {
  return static_cast<int>(std::max_element(values.begin(), values.end()) - values.begin());
}

namespace {
std::vector<std::uint64_t> as_words(const std::vector<long>& v) { return {v.begin(), v.end()}; }
std::vector<long> as_longs(const std::vector<std::uint64_t>& v) { return {v.begin(), v.end()}; }
}  // namespace

void save(Checkpoint& c, const std::string& prefix, const nn::Mlp<float>& net) {
  for (const auto& t : net.tensors()) c.put(prefix + t.name, t.value);
}

void restore(const Checkpoint& c, const std::string& prefix, nn::Mlp<float>& net) {
  for (auto& t : net.tensors()) {
    const auto v = c.floats(prefix + t.name, t.size());
    t.value.assign(v.begin(), v.end());
  }
}

void save(Checkpoint& c, const std::string& prefix, const nn::Optimizer& opt) {
  for (std::size_t i = 0; i < opt.state().size(); ++i)
    c.put(prefix + std::to_string(i), opt.state()[i]);
  c.put(prefix + "steps", static_cast<std::uint64_t>(opt.steps()));
}

void restore(const Checkpoint& c, const std::string& prefix, nn::Optimizer& opt) {
  auto& state = opt.state();
  for (std::size_t i = 0; i < state.size(); ++i) {
    const auto v = c.floats(prefix + std::to_string(i), state[i].size());
    state[i].assign(v.begin(), v.end());
  }
  opt.set_steps(static_cast<long>(c.word(prefix + "steps")));
}

void save(Checkpoint& c, const std::string& prefix, const LearningCurve& curve) {
  c.put(prefix + "episode_end", as_words(curve.episode_end));
  c.put(prefix + "episode_return", curve.episode_return);
  c.put(prefix + "episode_length", as_words(curve.episode_length));
  c.put(prefix + "eval_step", as_words(curve.eval_step));
  c.put(prefix + "eval_mean", curve.eval_mean);
  c.put(prefix + "steps", static_cast<std::uint64_t>(curve.steps));
}

void restore(const Checkpoint& c, const std::string& prefix, LearningCurve& curve) {
  curve.episode_end = as_longs(c.words(prefix + "episode_end"));
  const std::size_t n = curve.episode_end.size();
  curve.episode_return = c.doubles(prefix + "episode_return", n);
  curve.episode_length = as_longs(c.words(prefix + "episode_length", n));
  curve.eval_step = as_longs(c.words(prefix + "eval_step"));
  curve.eval_mean = c.doubles(prefix + "eval_mean", curve.eval_step.size());
  curve.steps = static_cast<long>(c.word(prefix + "steps"));
}

nn::OptimizerConfig adam(double learning_rate, double clip_norm) {
  nn::OptimizerConfig c;
  c.kind = nn::OptimizerKind::kAdam;
  c.lr.base = learning_rate;
  c.clip_norm = clip_norm;
  return c;
}

}  // namespace arbor::rl
