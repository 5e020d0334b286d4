// The trainer's side of the loop: batches drawn from the store's newest
// window, positions rebuilt by replaying each sample's moves, augmented by
// a random board symmetry where the game has them, and SGD steps on the net.
#pragma once

#include <concepts>
#include <functional>
#include <span>
#include <vector>

#include "games/symmetry.h"
#include "nn/training.h"
#include "selfplay/store.h"

namespace arbor::selfplay {

struct TrainConfig {
  int steps = 100;
  int batch = 256;
  std::int64_t window = 100000;
  double l2 = 1e-4;
  bool augment = true;
  int log_every = 10;
  float value_weight = 1.0f;   // 0: the policy alone (a supervised policy net)
  float policy_weight = 1.0f;  // 0: the value alone (AlphaGo's value net)
  // The value target (1 - w) z + w q, q the search's root value stored with
  // the sample: one game's outcome is a noisy label for a position, the
  // search's value a biased but steadier one. 0: the outcome alone.
  float root_value_weight = 0.0f;
  // The aux heads' loss weights, for a net with them (KataGo weighs its
  // ownership term 1.5 and its score term well below the value's).
  float ownership_weight = 1.5f;
  float score_weight = 0.5f;
};

// The position of a stored sample: `start` with the sample's moves played.
// Throws StoreError if a move is illegal (a damaged or foreign store).
template <Game S>
S replay(const S& start, const std::vector<int>& moves) {
  S s = start;
  for (int m : moves) {
    if (s.is_terminal() || !s.is_legal(static_cast<Action>(m)))
      throw StoreError("a stored game does not replay in this game's rules (move " +
                       std::to_string(m) + ")");
    s.apply(static_cast<Action>(m));
  }
  return s;
}

// Where stored games began when not all at one position: a game whose
// start is dealt (Stratego's armies) is rebuilt from each game's seed.
// The trainer's functions take either this or one start for every game.
template <Game S>
class DealtStart {
 public:
  explicit DealtStart(std::function<S(std::uint64_t game_seed)> deal) : deal_(std::move(deal)) {}
  S of(const StoredSample& sample) const { return deal_(sample.game_seed); }

 private:
  std::function<S(std::uint64_t)> deal_;
};

template <Game S>
const S& start_of(const S& start, const StoredSample&) {
  return start;
}
template <Game S>
S start_of(const DealtStart<S>& start, const StoredSample& sample) {
  return start.of(sample);
}

// A game that can score its final position for a net's aux heads (Go).
template <class S>
concept HasFinalOwnership = requires(const S& s, std::span<float> owner, float& margin) {
  { s.final_ownership(0, owner, margin) } -> std::same_as<bool>;
};

// Row `i` of the aux heads' targets: from the final position of the
// sample's game if it ended on the board, else none (mask 0: a resigned
// game, or a game that cannot score ownership).
template <Game S>
void fill_aux_targets(const S& position, const StoredSample& sample, int element, std::size_t i,
                      nn::TrainingBatch& batch, const nn::NetConfig& net) {
  batch.aux_mask[i] = 0.0f;
  if constexpr (HasFinalOwnership<S>) {
    const S last = replay(position, sample.later_moves);
    const auto area = static_cast<std::size_t>(net.area());
    thread_local std::vector<float> owner, moved;
    owner.assign(area, 0.0f);
    moved.assign(area, 0.0f);
    float margin = 0;
    if (!last.final_ownership(position.to_move(), owner, margin)) return;
    if (element != 0) transform_planes(PlaneShape{1, net.height, net.width}, element, owner, moved);
    const std::vector<float>& o = element != 0 ? moved : owner;
    std::copy(o.begin(), o.end(), batch.ownership.begin() + static_cast<std::ptrdiff_t>(i * area));
    batch.score[i] = margin;
    batch.aux_mask[i] = 1.0f;
  }
}

// `start`: the position every stored game began from, or a DealtStart.
template <class Start>
void fill_batch(const Start& start, const std::vector<StoredSample>& samples, bool augment,
                Rng& rng, nn::TrainingBatch& batch, const nn::NetConfig& net,
                float root_value_weight = 0.0f) {
  batch.resize(net, static_cast<int>(samples.size()), true);
  std::vector<float> planes(static_cast<std::size_t>(net.input_size())), moved(planes.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const auto s = replay(start_of(start, samples[i]), samples[i].moves);
    const PlaneShape shape = plane_shape_for(s, net.input_planes);  // the net's feature set
    encode_for(s, net.input_planes, planes);
    // The game's symmetry index, and how it moves the planes.
    const int symmetries = s.num_symmetries();
    int sym = 0;
    if (augment && symmetries > 1 && shape.height == shape.width)
      sym = static_cast<int>(rng.uniform(static_cast<std::uint32_t>(symmetries)));
    const int element = dihedral_element(symmetries, sym);
    if (sym != 0) transform_planes(shape, element, planes, moved);
    const std::vector<float>& in = sym != 0 ? moved : planes;
    std::copy(in.begin(), in.end(),
              batch.inputs.begin() + static_cast<std::ptrdiff_t>(i * planes.size()));
    const auto row = i * static_cast<std::size_t>(net.num_actions);
    std::fill_n(batch.legal.begin() + static_cast<std::ptrdiff_t>(row), net.num_actions, 0);
    ActionList legal;
    s.legal_actions(legal);
    for (Action a : legal)
      batch.legal[row + static_cast<std::size_t>(s.symmetry_action(sym, a))] = 1;
    float mass = 0;
    for (const auto& [a, p] : samples[i].policy) mass += p;
    for (const auto& [a, p] : samples[i].policy) {
      const auto target =
          row + static_cast<std::size_t>(s.symmetry_action(sym, static_cast<Action>(a)));
      if (!batch.legal[target]) throw StoreError("a stored policy puts weight on an illegal move");
      batch.policy[target] = p / mass;
    }
    batch.value[i] =
        (1 - root_value_weight) * samples[i].z + root_value_weight * samples[i].root_value;
    if (net.aux_heads) fill_aux_targets(s, samples[i], element, i, batch, net);
  }
}

struct TrainReport {
  std::vector<TrainingLog> logs;  // every log_every steps: the mean over those steps
  nn::LossTerms last;
};

// `config.steps` steps on batches from draw(n, rng) (n samples); throws
// StoreError if it gives none.
template <class Start, class Draw>
TrainReport train_on(const Start& start, Draw&& draw, nn::PolicyValueNet<float>& net,
                     nn::Optimizer& optimizer, const TrainConfig& config, Rng& rng,
                     std::int64_t model) {
  TrainReport report;
  nn::TrainingBatch batch;
  nn::LossTerms sum;
  int in_sum = 0;
  for (int step = 0; step < config.steps; ++step) {
    const std::vector<StoredSample> samples = draw(config.batch, rng);
    if (samples.empty()) throw StoreError("the store holds no samples to train on");
    fill_batch(start, samples, config.augment, rng, batch, net.config(), config.root_value_weight);
    batch.value_weight = config.value_weight;
    batch.policy_weight = config.policy_weight;
    batch.ownership_weight = config.ownership_weight;
    batch.score_weight = config.score_weight;
    const nn::StepReport r = nn::train_step(net, optimizer, batch, config.l2);
    report.last = r.loss;
    sum.policy += r.loss.policy;
    sum.value += r.loss.value;
    sum.l2 += r.loss.l2;
    if (++in_sum == config.log_every || step + 1 == config.steps) {
      report.logs.push_back({model, optimizer.steps(), sum.policy / in_sum, sum.value / in_sum,
                             sum.l2 / in_sum, r.learning_rate});
      sum = {};
      in_sum = 0;
    }
  }
  return report;
}

// The Zero trainer's data: uniform over the store's newest window.
template <class Start>
TrainReport train(const Start& start, Store& store, nn::PolicyValueNet<float>& net,
                  nn::Optimizer& optimizer, const TrainConfig& config, Rng& rng,
                  std::int64_t model) {
  return train_on(
      start, [&](int n, Rng& r) { return store.sample_window(config.window, n, r); }, net,
      optimizer, config, rng, model);
}

// Top-1 accuracy of the net's policy (its most probable legal move against
// the sample's most probable target move) and the mean squared error of its
// value, over `samples`, in inference mode; with the top-1 accuracy of a
// uniform choice among the legal moves (the mean of 1 / legal moves) to
// compare against.
struct PolicyAccuracy {
  double top1 = 0;
  double uniform_top1 = 0;
  double value_mse = 0;
  std::int64_t positions = 0;
};

template <class Start>
PolicyAccuracy policy_accuracy(const Start& start, const std::vector<StoredSample>& samples,
                               nn::PolicyValueNet<float>& net, int batch_size = 256) {
  PolicyAccuracy out;
  nn::TrainingBatch batch;
  Rng unused(0);
  nn::Buffer<float> logits, values;
  const int actions = net.config().num_actions;
  for (std::size_t first = 0; first < samples.size();
       first += static_cast<std::size_t>(batch_size)) {
    const std::vector<StoredSample> part(
        samples.begin() + static_cast<std::ptrdiff_t>(first),
        samples.begin() + static_cast<std::ptrdiff_t>(std::min(
                              samples.size(), first + static_cast<std::size_t>(batch_size))));
    fill_batch(start, part, false, unused, batch, net.config());
    const auto n = static_cast<std::size_t>(batch.size);
    logits.resize(n * static_cast<std::size_t>(actions));
    values.resize(n);
    net.forward(batch.inputs, batch.size, logits, values, false);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t row = i * static_cast<std::size_t>(actions);
      int guess = -1, target = -1, legal = 0;
      for (int a = 0; a < actions; ++a) {
        if (!batch.legal[row + static_cast<std::size_t>(a)]) continue;
        ++legal;
        if (guess < 0 || logits[row + a] > logits[row + static_cast<std::size_t>(guess)]) guess = a;
        if (target < 0 ||
            batch.policy[row + a] > batch.policy[row + static_cast<std::size_t>(target)])
          target = a;
      }
      out.top1 += guess == target ? 1 : 0;
      out.uniform_top1 += 1.0 / legal;
      const double err = static_cast<double>(values[i]) - batch.value[i];
      out.value_mse += err * err;
    }
    out.positions += static_cast<std::int64_t>(n);
  }
  if (out.positions > 0) {
    out.top1 /= static_cast<double>(out.positions);
    out.uniform_top1 /= static_cast<double>(out.positions);
    out.value_mse /= static_cast<double>(out.positions);
  }
  return out;
}

// The mean squared error, over `samples`, of the value that rollouts alone
// estimate: the mean result, for the player to move, of `rollouts` playouts
// from each position (`rollout(state, rng)` returns the final Returns).
// AlphaGo set its value net against this estimate by the fast rollout
// policy. Rollouts are seeded one position at a time, so the figure does
// not depend on the order of the samples.
template <Game S, class Rollout>
double rollout_value_mse(const S& start, const std::vector<StoredSample>& samples,
                         const Rollout& rollout, int rollouts, std::uint64_t seed) {
  if (samples.empty() || rollouts <= 0) return 0.0;
  double mse = 0;
  for (const StoredSample& sample : samples) {
    const S s = replay(start, sample.moves);
    const auto mover = static_cast<std::size_t>(s.to_move());
    Rng rng(seed * 0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(sample.id));
    double sum = 0;
    for (int k = 0; k < rollouts; ++k) sum += rollout(s, rng)[mover];
    const double err = sum / rollouts - static_cast<double>(sample.z);
    mse += err * err;
  }
  return mse / static_cast<double>(samples.size());
}

}  // namespace arbor::selfplay
