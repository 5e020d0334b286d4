// AlphaGo's fast rollout policy: a linear softmax over local features
// (games/go/move_features.h), trained by SGD on the expert moves.
//   arbor rollout-train --db run.sqlite [--epochs E --lr A]
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "cli/alphago/run.h"
#include "games/go/move_features.h"
#include "nn/linear_policy.h"

namespace arbor::cli {
namespace alphago {
namespace {

struct RolloutTrainConfig {
  int epochs = 4;
  double rollout_lr = 0.05;
  int eval_positions = 5000;
};

void bind_rollout_train(Options& o, RolloutTrainConfig& c) {
  o.add("epochs", &c.epochs, "Passes over the training positions", 1, 100000);
  o.add("lr", &c.rollout_lr, "SGD step size", 1e-6, 10.0);
  o.add("eval-positions", &c.eval_positions, "Held-out positions evaluated (0: all)", 0,
        100'000'000);
}

// The legal moves of a position as the rollout policy sees them (pass
// included); `target`, if given, becomes the index of that action.
void rollout_candidates(const go::State& s, go::MoveFeatures& features, nn::Candidates& out,
                        ActionList& actions) {
  const auto& moves = s.moves();
  const go::Point last = moves.empty() ? go::kNoPoint : moves[moves.size() - 1].point;
  features.prepare(s.board(), s.color_to_move(), last);
  out.clear();
  s.legal_actions(actions);
  std::array<int, go::move_feature::kMaxActive> ids;
  for (const Action a : actions) {
    const go::Point p = s.point_of(a);
    if (p == go::kNoPoint) {
      ids[0] = go::move_feature::kPass;
      out.add(std::span<const int>(ids.data(), 1));
    } else {
      const int n = features.features(p, ids);
      out.add(std::span<const int>(ids.data(), static_cast<std::size_t>(n)));
    }
  }
}

struct RolloutExample {
  nn::Candidates candidates;
  int target = 0;
  double uniform = 0;  // 1 / candidates
};

std::vector<RolloutExample> rollout_examples(const go::State& start,
                                             const std::vector<selfplay::StoredSample>& samples) {
  std::vector<RolloutExample> out;
  out.reserve(samples.size());
  go::MoveFeatures features;
  ActionList actions;
  for (const auto& sample : samples) {
    const go::State s = selfplay::replay(start, sample.moves);
    RolloutExample e;
    rollout_candidates(s, features, e.candidates, actions);
    const auto top =
        std::max_element(sample.policy.begin(), sample.policy.end(),
                         [](const auto& a, const auto& b) { return a.second < b.second; });
    const auto at = std::find(actions.begin(), actions.end(), static_cast<Action>(top->first));
    if (at == actions.end()) throw selfplay::StoreError("a stored expert move is not legal");
    e.target = static_cast<int>(at - actions.begin());
    e.uniform = 1.0 / static_cast<double>(actions.size());
    out.push_back(std::move(e));
  }
  return out;
}

// AlphaGo's fast rollout policy: a linear softmax over local features,
// trained by SGD on the expert moves; its held-out accuracy and its speed
// (features, softmax and a sampled move, per move) are reported.
int rollout_train(selfplay::Store& store, const Run& run, const RolloutTrainConfig& c) {
  const go::State start = start_of(run);
  Rng split_rng(static_cast<std::uint64_t>(run.seed) + 17);
  const auto train =
      rollout_examples(start, supervised_samples(store, selfplay::Split::kTrain, 0, split_rng));
  if (train.empty())
    throw selfplay::StoreError(
        "the store holds no expert positions (run expert-games or "
        "import-sgf first)");
  const auto held =
      supervised_samples(store, selfplay::Split::kHeldOut, c.eval_positions, split_rng);
  const auto held_out = rollout_examples(start, held);
  nn::LinearPolicy policy(go::move_feature::kCount);
  Rng rng(static_cast<std::uint64_t>(run.seed));
  std::vector<std::size_t> order(train.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  const auto accuracy = [&](const std::vector<RolloutExample>& set) {
    double hits = 0;
    for (const auto& e : set) hits += policy.best(e.candidates) == e.target ? 1 : 0;
    return set.empty() ? 0.0 : hits / static_cast<double>(set.size());
  };
  for (int epoch = 0; epoch < c.epochs; ++epoch) {
    for (std::size_t i = order.size(); i > 1; --i)
      std::swap(order[i - 1], order[rng.uniform(static_cast<std::uint32_t>(i))]);
    double loss = 0;
    for (const std::size_t i : order)
      loss +=
          policy.sgd_step(train[i].candidates, train[i].target, static_cast<float>(c.rollout_lr));
    std::printf(
        "rollout-train: epoch %d, log-loss %.4f, top-1 on training %.1f%%, held-out %.1f%%\n",
        epoch + 1, loss / static_cast<double>(train.size()), 100.0 * accuracy(train),
        100.0 * accuracy(held_out));
    std::fflush(stdout);
  }
  double uniform = 0;
  for (const auto& e : held_out) uniform += e.uniform;
  if (!held_out.empty()) uniform /= static_cast<double>(held_out.size());

  // Speed as a rollout pays it: features of every legal point, the
  // softmax, one sampled move; positions from the held-out games.
  const auto& speed_samples = held.empty() ? std::vector<selfplay::StoredSample>{} : held;
  std::vector<go::State> positions;
  for (const auto& sample : speed_samples)
    positions.push_back(selfplay::replay(start, sample.moves));
  go::MoveFeatures features;
  nn::Candidates candidates;
  ActionList actions;
  std::vector<float> probs;
  std::int64_t moves = 0, checksum = 0;
  const auto t0 = std::chrono::steady_clock::now();
  double seconds = 0;
  while (!positions.empty() && (seconds < 0.5 || moves < 1000)) {
    for (const go::State& s : positions) {
      rollout_candidates(s, features, candidates, actions);
      policy.probabilities(candidates, probs);
      float x = static_cast<float>(rng.uniform_double());
      int pick = 0;
      while (pick + 1 < candidates.size() && (x -= probs[static_cast<std::size_t>(pick)]) > 0)
        ++pick;
      checksum += pick;
      ++moves;
    }
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  const double us_per_move = moves > 0 ? 1e6 * seconds / static_cast<double>(moves) : 0.0;

  const std::string dir = models_dir(run.db);
  std::filesystem::create_directories(dir);
  const int generation = next_generation(store, "rollout");
  char name[64];
  std::snprintf(name, sizeof name, "rollout-%04d.arblin", generation);
  const std::string path = (std::filesystem::path(dir) / name).string();
  policy.save(path, rollout_tag_of(start));
  const double top1 = accuracy(held_out);
  std::ostringstream metrics;
  metrics << "top1=" << top1 << " uniform_top1=" << uniform << " held_out=" << held_out.size()
          << " us_per_move=" << us_per_move;
  store.add_model({0, generation, path, file_digest(path), metrics.str(), false, "rollout"});
  std::printf(
      "rollout-train: %s (generation %d); held-out top-1 %.1f%% against uniform's %.1f%% over %zu "
      "positions; %.2f us a move (%.0f moves/s, checksum %lld)\n",
      path.c_str(), generation, 100.0 * top1, 100.0 * uniform, held_out.size(), us_per_move,
      us_per_move > 0 ? 1e6 / us_per_move : 0.0, static_cast<long long>(checksum % 1000));
  return 0;
}

}  // namespace
}  // namespace alphago

Command add_rollout_train_command(CLI::App& parent) {
  return alphago::command(parent, "rollout-train",
                          "Train the fast rollout policy (a linear softmax over local features) "
                          "on the expert data",
                          alphago::bind_rollout_train, alphago::rollout_train);
}

}  // namespace arbor::cli
