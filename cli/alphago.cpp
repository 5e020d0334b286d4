// The AlphaGo pipeline's supervised half, over one run's store:
//   arbor expert-games --db run.sqlite --engine "gnugo --mode gtp --seed {game}" --games N
//   arbor import-sgf   --db run.sqlite --path DIR
//   arbor sl-train     --db run.sqlite --steps S --batch B
// Expert games are stored like self-play games (source "expert" or "sgf"),
// each expert move a sample whose policy is that move alone and whose z is
// the game's result for the mover; the SL policy net learns to predict the
// move and reports its top-1 accuracy on the held-out games.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "cli/command.h"
#include "cli/match_stats.h"
#include "cli/options.h"
#include "cli/zero_run.h"
#include "engine/rollout.h"
#include "games/go/move_features.h"
#include "gtp/gtp_client.h"
#include "gtp/sgf.h"
#include "nn/linear_policy.h"
#include "nn/optimizer.h"
#include "selfplay/policy_games.h"
#include "selfplay/trainer.h"

namespace arbor::cli {
namespace {

struct ExpertConfig {
  std::string db;
  int size = 9;
  std::int64_t seed = 1;
  // expert-games
  std::string engine = "/usr/games/gnugo --mode gtp --level {level} --seed {game}";
  std::string levels = "10";
  int games = 10;
  int random_moves = 4;
  double move_timeout = 60.0;
  std::string sgf_dir;
  // import-sgf
  std::string path;
  // sl-train
  std::string preset = "small";
  int steps = 1000;
  int batch = 128;
  std::string optimizer = "sgd";
  double lr = 0.02;
  double l2 = 1e-4;
  int eval_every = 0;  // 0: at the end only
  int eval_positions = 5000;
  // rollout-train
  int epochs = 4;
  double rollout_lr = 0.05;
  // rl-policy
  int iterations = 50;
  int games_per_iteration = 32;
  int save_every = 0;  // 0: once, at the end
  int eval_games = 100;
  std::string baseline = "mean";
  // value-train
  int rollouts = 32;  // per held-out position, for the rollout-only estimate
};

GameChoice go_of(const ExpertConfig& c) { return GameChoice{"go", c.size}; }

go::State start_of(const ExpertConfig& c) { return go::State{c.size}; }

// "{game}" and "{level}" in the engine's command line, per game.
std::string engine_line(std::string command, std::int64_t game, int level) {
  const auto put = [&](const std::string& key, const std::string& value) {
    for (std::size_t pos; (pos = command.find(key)) != std::string::npos;)
      command.replace(pos, key.size(), value);
  };
  put("{game}", std::to_string(game));
  put("{level}", std::to_string(level));
  return command;
}

std::vector<int> parse_levels(const std::string& text) {
  std::vector<int> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    try {
      std::size_t used = 0;
      const int level = std::stoi(item, &used);
      if (used != item.size() || level < 0 || level > 100) throw std::invalid_argument(item);
      out.push_back(level);
    } catch (const std::exception&) {
      throw ConfigError("levels: '" + item + "' is not a level 0..100");
    }
  }
  if (out.empty()) throw ConfigError("levels: at least one level is needed");
  return out;
}

// +1 when Black won, -1 when White did, 0 for a draw or no result, from
// an SGF RE or a GTP final_score ("B+3.5", "W+R", "0", "Draw").
float result_of(const std::string& text) {
  if (text.size() >= 2 && text[1] == '+') {
    if (text[0] == 'B' || text[0] == 'b') return 1.0f;
    if (text[0] == 'W' || text[0] == 'w') return -1.0f;
  }
  return 0.0f;
}

// The game record of a finished game: every move from `first_expert_ply`
// on is a sample of the expert's choice.
selfplay::GameRecord expert_record(const std::vector<int>& moves, int first_expert_ply,
                                   float result, const std::string& source,
                                   const std::string& worker, std::uint64_t seed, double seconds) {
  selfplay::GameRecord g;
  g.source = source;
  g.worker = worker;
  g.seed = seed;
  g.result = result;
  g.moves = moves;
  g.seconds = seconds;
  for (int ply = first_expert_ply; ply < static_cast<int>(moves.size()); ++ply) {
    selfplay::SampleRecord s;
    s.ply = ply;
    s.to_move = ply % 2;
    s.z = s.to_move == 0 ? result : -result;
    s.policy = {{moves[static_cast<std::size_t>(ply)], 1.0f}};
    g.samples.push_back(std::move(s));
  }
  return g;
}

// One game of the engine against itself after `random_moves` uniformly
// random opening moves (no passes) of Arbor's choosing. Throws
// gtp::EngineFailure when the engine fails; nothing is stored then.
selfplay::GameRecord play_expert_game(const ExpertConfig& c, const go::State& start,
                                      const std::string& command, std::uint64_t seed) {
  const auto t0 = std::chrono::steady_clock::now();
  gtp::GtpClient engine(command);
  const go::Rules rules = start.rules();
  for (const std::string& cmd : {"boardsize " + std::to_string(c.size), std::string("clear_board"),
                                 "komi " + std::to_string(rules.komi)}) {
    const auto r = engine.send(cmd, c.move_timeout);
    if (!r.ok) throw gtp::EngineFailure("refused '" + cmd + "': " + r.text);
  }
  go::State state = start;
  std::vector<int> moves;
  Rng rng(seed);
  const char* colours[2] = {"b", "w"};
  for (int i = 0; i < c.random_moves && !state.is_terminal(); ++i) {
    ActionList legal;
    state.legal_actions(legal);
    ActionList placements;
    for (Action a : legal)
      if (state.point_of(a) != go::kNoPoint) placements.push_back(a);
    if (placements.empty()) break;
    const Action a = placements[rng.uniform(static_cast<std::uint32_t>(placements.size()))];
    const int colour = state.to_move();
    const auto r = engine.send(
        std::string("play ") + colours[colour] + " " + state.action_to_string(a), c.move_timeout);
    if (!r.ok) throw gtp::EngineFailure("refused the legal move " + state.action_to_string(a));
    state.apply(a);
    moves.push_back(a);
  }
  const int first_expert_ply = static_cast<int>(moves.size());
  float result = 0;
  bool resigned = false;
  while (!state.is_terminal()) {
    const int colour = state.to_move();
    const auto r = engine.send(std::string("genmove ") + colours[colour], c.move_timeout);
    if (!r.ok) throw gtp::EngineFailure("failed genmove: " + r.text);
    std::string answer = r.text;
    for (char& ch : answer) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (answer == "resign") {
      result = colour == 0 ? -1.0f : 1.0f;
      resigned = true;
      break;
    }
    const auto action = state.parse_action(answer);
    if (!action || !state.is_legal(*action))
      throw gtp::EngineFailure("played an illegal move '" + r.text + "'");
    state.apply(*action);
    moves.push_back(*action);
  }
  if (!resigned) {
    // The expert's own count settles dead stones; Arbor's area count of
    // the board as it stands is the fallback.
    const auto score = engine.send("final_score", c.move_timeout);
    result = score.ok ? result_of(score.text) : (state.score() > 0 ? 1.0f : -1.0f);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return expert_record(moves, first_expert_ply, result, selfplay::kExpertSource, command, seed,
                       seconds);
}

void write_sgf(const ExpertConfig& c, const go::State& start, const selfplay::GameRecord& g,
               std::int64_t id) {
  if (c.sgf_dir.empty()) return;
  std::filesystem::create_directories(c.sgf_dir);
  go::State s = start;
  for (int m : g.moves) s.apply(static_cast<Action>(m));
  const std::string result = g.result > 0 ? "B+" : g.result < 0 ? "W+" : "0";
  std::ofstream(std::filesystem::path(c.sgf_dir) / ("expert-" + std::to_string(id) + ".sgf"))
      << sgf::write_go(sgf::record_of(s, g.worker, g.worker, result));
}

int expert_games(selfplay::Store& store, const ExpertConfig& c) {
  const go::State start = start_of(c);
  const std::vector<int> levels = parse_levels(c.levels);
  // Numbered on from the games already stored, so a resumed run plays new
  // seeds instead of repeating old games.
  const std::int64_t done = store.game_count(selfplay::kExpertSource);
  int stored = 0, failed_in_a_row = 0;
  std::int64_t samples = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::int64_t k = done; k < done + c.games; ++k) {
    const int level =
        levels[static_cast<std::size_t>(k % static_cast<std::int64_t>(levels.size()))];
    const std::string command = engine_line(c.engine, k + 1, level);
    const std::uint64_t seed =
        static_cast<std::uint64_t>(c.seed) * 1'000'003ULL + static_cast<std::uint64_t>(k);
    try {
      const selfplay::GameRecord g = play_expert_game(c, start, command, seed);
      const std::int64_t id = store.add_game(g);
      write_sgf(c, start, g, id);
      ++stored;
      samples += static_cast<std::int64_t>(g.samples.size());
      failed_in_a_row = 0;
      std::printf("expert game %lld: %zu moves, %s, level %d\n", static_cast<long long>(k + 1),
                  g.moves.size(),
                  g.result > 0   ? "B+"
                  : g.result < 0 ? "W+"
                                 : "draw",
                  level);
      std::fflush(stdout);
    } catch (const gtp::EngineFailure& e) {
      std::fprintf(stderr, "arbor expert-games: game %lld not stored: %s\n",
                   static_cast<long long>(k + 1), e.what());
      if (++failed_in_a_row == 3)
        throw gtp::EngineFailure("three games in a row failed; is '" + command + "' a GTP engine?");
    }
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf(
      "expert-games: %d games, %lld samples stored in %.1f s; the store has %lld expert "
      "games\n",
      stored, static_cast<long long>(samples), seconds,
      static_cast<long long>(store.game_count(selfplay::kExpertSource)));
  return 0;
}

// Every .sgf file under `path` (or `path` itself): games of the store's
// size from an empty board are stored; the rest are counted with a reason.
int import_sgf(selfplay::Store& store, const ExpertConfig& c) {
  namespace fs = std::filesystem;
  const go::State start = start_of(c);
  std::vector<fs::path> files;
  std::error_code ec;
  if (fs::is_directory(c.path, ec)) {
    for (const auto& e : fs::recursive_directory_iterator(c.path, ec))
      if (e.is_regular_file() && e.path().extension() == ".sgf") files.push_back(e.path());
    std::sort(files.begin(), files.end());
  } else if (fs::is_regular_file(c.path, ec)) {
    files.push_back(c.path);
  } else {
    throw ConfigError("path: " + c.path + " is neither an SGF file nor a directory");
  }
  int imported = 0, duplicates = 0, other_size = 0, setup = 0, broken = 0;
  for (const fs::path& file : files) {
    std::ifstream in(file, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    try {
      const sgf::GoRecord record = sgf::read_go(text.str());
      if (record.size != c.size) {
        ++other_size;
        continue;
      }
      if (!record.setup.empty() || record.handicap > 0) {
        ++setup;  // the trainer replays samples from an empty board
        continue;
      }
      // One replay checks every move, under the store's rules.
      go::State s = start;
      std::vector<int> moves;
      for (std::size_t i = 0; i < record.moves.size(); ++i) {
        const Action a = s.action_of(record.moves[i].point);
        if (s.is_terminal() || !s.is_legal(a))
          throw sgf::SgfError(i < record.move_offsets.size() ? record.move_offsets[i] : 0,
                              "move " + std::to_string(i + 1) + " is illegal");
        s.apply(a);
        moves.push_back(a);
      }
      if (store.has_game(selfplay::kSgfSource, moves)) {
        ++duplicates;
        continue;
      }
      store.add_game(expert_record(moves, 0, result_of(record.result), selfplay::kSgfSource,
                                   file.filename().string(), 0, 0.0));
      ++imported;
    } catch (const sgf::SgfError& e) {
      std::fprintf(stderr, "arbor import-sgf: %s: %s\n", file.string().c_str(), e.what());
      ++broken;
    }
  }
  std::printf(
      "import-sgf: %d games imported from %zu files; skipped %d already stored, %d of another "
      "size, %d with setup stones or handicap, %d unreadable\n",
      imported, files.size(), duplicates, other_size, setup, broken);
  return 0;
}

std::vector<selfplay::StoredSample> supervised_samples(selfplay::Store& store,
                                                       selfplay::Split split, int limit, Rng& rng) {
  std::vector<std::int64_t> ids;
  for (const std::string& source : {selfplay::kExpertSource, selfplay::kSgfSource}) {
    const auto more = store.sample_ids(source, split);
    ids.insert(ids.end(), more.begin(), more.end());
  }
  if (limit > 0 && static_cast<int>(ids.size()) > limit) {
    // A seeded subset, the same for every evaluation of a run.
    for (int i = 0; i < limit; ++i)
      std::swap(ids[static_cast<std::size_t>(i)],
                ids[static_cast<std::size_t>(i) + rng.uniform(static_cast<std::uint32_t>(
                                                      ids.size() - static_cast<std::size_t>(i)))]);
    ids.resize(static_cast<std::size_t>(limit));
  }
  return store.samples_by_id(ids);
}

int sl_train(selfplay::Store& store, const ExpertConfig& c) {
  const go::State start = start_of(c);
  const std::string role = "sl-policy";
  std::vector<std::int64_t> train_ids;
  for (const std::string& source : {selfplay::kExpertSource, selfplay::kSgfSource}) {
    const auto more = store.sample_ids(source, selfplay::Split::kTrain);
    train_ids.insert(train_ids.end(), more.begin(), more.end());
  }
  if (train_ids.empty())
    throw selfplay::StoreError(
        "the store holds no expert positions (run expert-games or "
        "import-sgf first)");
  Rng eval_rng(static_cast<std::uint64_t>(c.seed) + 17);
  const auto held_out =
      supervised_samples(store, selfplay::Split::kHeldOut, c.eval_positions, eval_rng);
  if (held_out.empty())
    std::fprintf(stderr,
                 "arbor sl-train: warning: no held-out positions yet (every %dth game by id is "
                 "held out); the accuracy below is of none\n",
                 selfplay::kHeldOutEvery);

  // Continue the newest generation, or start one from fresh weights.
  std::optional<LoadedModel> latest = newest_usable(store, start, false, role);
  std::unique_ptr<nn::PolicyValueNet<float>> fresh;
  nn::PolicyValueNet<float>* net = nullptr;
  nn::OptimizerConfig oc;
  oc.kind = nn::optimizer_kind(c.optimizer);
  oc.lr.base = c.lr;
  std::optional<nn::Optimizer> opt;
  if (latest) {
    net = latest->net.net.get();
    if (latest->net.optimizer && latest->net.optimizer->config.kind == oc.kind)
      opt.emplace(latest->net.restore_optimizer(oc));
  } else {
    fresh = std::make_unique<nn::PolicyValueNet<float>>(net_config_of(start, c.preset));
    Rng init(static_cast<std::uint64_t>(c.seed));
    fresh->init(init);
    net = fresh.get();
  }
  if (!opt) opt.emplace(oc, *net);

  selfplay::TrainConfig tc;
  tc.batch = c.batch;
  tc.l2 = c.l2;
  tc.value_weight = 0.0f;  // AlphaGo's SL net is a policy; its value head is left alone
  Rng rng(static_cast<std::uint64_t>(c.seed) * 7919 + static_cast<std::uint64_t>(opt->steps()));
  const auto draw = [&](int n, Rng& r) {
    std::vector<std::int64_t> pick(static_cast<std::size_t>(n));
    for (auto& id : pick) id = train_ids[r.uniform(static_cast<std::uint32_t>(train_ids.size()))];
    return store.samples_by_id(pick);
  };
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<selfplay::TrainingLog> logs;
  selfplay::PolicyAccuracy acc;
  const int every = c.eval_every > 0 ? c.eval_every : c.steps;
  for (int done = 0; done < c.steps;) {
    tc.steps = std::min(every, c.steps - done);
    const auto r = selfplay::train_on(start, draw, *net, *opt, tc, rng, 0);
    logs.insert(logs.end(), r.logs.begin(), r.logs.end());
    done += tc.steps;
    acc = selfplay::policy_accuracy(start, held_out, *net);
    std::printf(
        "sl-train: step %ld, policy loss %.4f, held-out top-1 %.1f%% of %lld positions (uniform "
        "over the legal moves: %.1f%%)\n",
        static_cast<long>(opt->steps()), r.last.policy, 100.0 * acc.top1,
        static_cast<long long>(acc.positions), 100.0 * acc.uniform_top1);
    std::fflush(stdout);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const int generation = next_generation(store, role);
  std::ostringstream metrics;
  metrics << "top1=" << acc.top1 << " uniform_top1=" << acc.uniform_top1
          << " held_out=" << acc.positions << " train_positions=" << train_ids.size();
  const std::string path =
      write_model(store, *net, &*opt, generation, c.db, start, false, metrics.str(), logs, role)
          .path;
  std::printf(
      "sl-train: %s (generation %d), %d steps in %.1f s (%.0f samples/s); held-out top-1 "
      "%.1f%% against uniform's %.1f%%\n",
      path.c_str(), generation, c.steps, seconds, c.steps * c.batch / std::max(seconds, 1e-9),
      100.0 * acc.top1, 100.0 * acc.uniform_top1);
  return 0;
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
int rollout_train(selfplay::Store& store, const ExpertConfig& c) {
  const go::State start = start_of(c);
  Rng split_rng(static_cast<std::uint64_t>(c.seed) + 17);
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
  Rng rng(static_cast<std::uint64_t>(c.seed));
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

  const std::string dir = models_dir(c.db);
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

// The newest usable generation of a role, or nullopt.
std::optional<LoadedModel> newest_of(selfplay::Store& store, const go::State& start,
                                     const std::string& role) {
  return newest_usable(store, start, false, role);
}

// Games of two raw policies with colours alternating; the score of the
// first net.
double policy_match(const go::State& start, nn::InferenceNet& a, nn::InferenceNet& b, int games,
                    Rng& rng, int* wins, int* draws) {
  *wins = *draws = 0;
  for (int k = 0; k < games; ++k) {
    const bool a_black = k % 2 == 0;
    nn::InferenceNet* const nets[2] = {a_black ? &a : &b, a_black ? &b : &a};
    const selfplay::PolicyGame g = selfplay::play_policy_game(start, nets, rng, 1000);
    const float r = g.returns[a_black ? 0 : 1];
    if (r > 0) ++*wins;
    if (r == 0) ++*draws;
  }
  return (*wins + 0.5 * *draws) / std::max(1, games);
}

// AlphaGo's RL policy: REINFORCE from games of the current policy against
// a randomly chosen earlier one (the SL policy and every saved generation),
// starting from the SL policy; z the game's result, a mean baseline.
int rl_policy(selfplay::Store& store, const ExpertConfig& c) {
  const go::State start = start_of(c);
  std::optional<LoadedModel> sl = newest_of(store, start, "sl-policy");
  if (!sl) throw selfplay::StoreError("the store has no SL policy net (run sl-train first)");
  std::optional<LoadedModel> current = newest_of(store, start, "rl-policy");
  nn::PolicyValueNet<float>& net = current ? *current->net.net : *sl->net.net;
  std::vector<std::string> pool{sl->row.path};
  for (const auto& row : store.models("rl-policy")) pool.push_back(row.path);
  std::map<std::string, std::unique_ptr<nn::InferenceNet>> opponents;
  const auto opponent = [&](const std::string& path) -> nn::InferenceNet& {
    auto& slot = opponents[path];
    if (!slot) slot = std::make_unique<nn::InferenceNet>(*nn::load_net(path).net, 1);
    return *slot;
  };
  nn::OptimizerConfig oc;
  oc.kind = nn::optimizer_kind(c.optimizer);
  oc.lr.base = c.lr;
  nn::Optimizer opt(oc, net);
  Rng rng(static_cast<std::uint64_t>(c.seed) * 7919 +
          static_cast<std::uint64_t>(store.models("rl-policy").size()));
  const int save_every = c.save_every > 0 ? c.save_every : c.iterations;
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<selfplay::TrainingLog> logs;
  std::string last_path;
  for (int it = 1; it <= c.iterations; ++it) {
    nn::InferenceNet me(net, 1);
    const std::string& against = pool[rng.uniform(static_cast<std::uint32_t>(pool.size()))];
    nn::InferenceNet& other = opponent(against);
    std::vector<selfplay::PolicyGame> games;
    std::vector<int> seat;
    double mean_z = 0;
    for (int k = 0; k < c.games_per_iteration; ++k) {
      const int my_seat = k % 2;
      nn::InferenceNet* const nets[2] = {my_seat == 0 ? &me : &other, my_seat == 0 ? &other : &me};
      games.push_back(selfplay::play_policy_game(start, nets, rng, 1000));
      seat.push_back(my_seat);
      mean_z += games.back().returns[static_cast<std::size_t>(my_seat)];
    }
    mean_z /= c.games_per_iteration;
    nn::TrainingBatch batch;
    selfplay::reinforce_batch(start, games, seat,
                              c.baseline == "mean" ? static_cast<float>(mean_z) : 0.0f,
                              net.config(), batch);
    if (batch.size == 0) continue;
    const nn::StepReport r = nn::train_step(net, opt, batch, c.l2);
    logs.push_back({0, opt.steps(), r.loss.policy, mean_z, r.loss.l2, r.learning_rate});
    if (it % 10 == 0 || it == c.iterations)
      std::printf("rl-policy: iteration %d, score %.3f against %s, %d positions\n", it,
                  0.5 * (mean_z + 1.0), std::filesystem::path(against).filename().c_str(),
                  batch.size);
    if (it % save_every == 0 || it == c.iterations) {
      const int generation = next_generation(store, "rl-policy");
      std::ostringstream metrics;
      metrics << "iterations=" << it << " games_per_iteration=" << c.games_per_iteration;
      last_path = write_model(store, net, &opt, generation, c.db, start, false, metrics.str(), logs,
                              "rl-policy")
                      .path;
      logs.clear();
      pool.push_back(last_path);
    }
    std::fflush(stdout);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // The yardstick: the new policy against the SL policy it started from.
  // (From its file: when the run starts from the SL policy, `net` is it.)
  nn::InferenceNet me(net, 1);
  int wins = 0, draws = 0;
  Rng eval_rng(static_cast<std::uint64_t>(c.seed) + 99);
  const double score =
      policy_match(start, me, opponent(sl->row.path), c.eval_games, eval_rng, &wins, &draws);
  const auto [lo, hi] = wilson(score * c.eval_games, c.eval_games);
  std::printf(
      "rl-policy: %s after %d iterations (%.1f s); against the SL policy %.1f%% of %d games "
      "[%.1f%%, %.1f%%] (+%d =%d)\n",
      last_path.c_str(), c.iterations, seconds, 100.0 * score, c.eval_games, 100.0 * lo, 100.0 * hi,
      wins, draws);
  return 0;
}

// AlphaGo's value-net data, one position per game so that the positions
// are not correlated: the SL policy plays a random number U of moves, one
// uniformly random legal move follows, and the RL policy plays both sides
// to the end; the position after the random move is stored with z.
int value_games(selfplay::Store& store, const ExpertConfig& c) {
  const go::State start = start_of(c);
  std::optional<LoadedModel> sl = newest_of(store, start, "sl-policy");
  std::optional<LoadedModel> rl = newest_of(store, start, "rl-policy");
  if (!sl || !rl)
    throw selfplay::StoreError(
        "the value net's games need the SL and the RL policy (run "
        "sl-train and rl-policy first)");
  nn::InferenceNet sl_net(*sl->net.net, 1), rl_net(*rl->net.net, 1);
  const std::int64_t done = store.game_count(selfplay::kValueSource);
  const int area = c.size * c.size;
  int stored = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (std::int64_t k = done; k < done + c.games; ++k) {
    const std::uint64_t seed =
        static_cast<std::uint64_t>(c.seed) * 1'000'003ULL + static_cast<std::uint64_t>(k);
    Rng rng(seed);
    // A game that ends before its sampled position is played again.
    for (int attempt = 0; attempt < 100; ++attempt) {
      const int u = static_cast<int>(rng.uniform(static_cast<std::uint32_t>(area)));
      go::State s = start;
      std::vector<int> moves;
      while (!s.is_terminal() && static_cast<int>(moves.size()) < u) {
        const Action a = selfplay::sample_policy_move(s, sl_net, rng);
        s.apply(a);
        moves.push_back(a);
      }
      if (s.is_terminal()) continue;
      ActionList legal;
      selfplay::policy_candidates(s, legal);
      const Action random_move = legal[rng.uniform(static_cast<std::uint32_t>(legal.size()))];
      s.apply(random_move);
      moves.push_back(random_move);
      if (s.is_terminal()) continue;
      const int ply = static_cast<int>(moves.size());
      while (!s.is_terminal()) {
        const Action a = selfplay::sample_policy_move(s, rl_net, rng);
        s.apply(a);
        moves.push_back(a);
      }
      const Returns r = s.returns();
      selfplay::GameRecord g;
      g.source = selfplay::kValueSource;
      g.worker = "sl " + sl->row.path + " / rl " + rl->row.path;
      g.seed = seed;
      g.result = r[0];
      g.moves = moves;
      selfplay::SampleRecord sample;
      sample.ply = ply;
      sample.to_move = ply % 2;
      sample.z = r[static_cast<std::size_t>(ply % 2)];
      sample.policy = {{moves[static_cast<std::size_t>(ply)], 1.0f}};
      g.samples.push_back(sample);
      store.add_game(g);
      ++stored;
      break;
    }
  }
  std::printf("value-games: %d games (one position each) in %.1f s; the store has %lld\n", stored,
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
              static_cast<long long>(store.game_count(selfplay::kValueSource)));
  return 0;
}

// The store's newest fast rollout policy that loads for this board, or
// nullopt (a damaged file is skipped with a warning).
std::optional<nn::LinearPolicy> newest_rollout_policy(selfplay::Store& store,
                                                      const go::State& start) {
  const auto rows = store.models("rollout");
  for (auto it = rows.rbegin(); it != rows.rend(); ++it) {
    try {
      return nn::LinearPolicy::load(it->path, rollout_tag_of(start));
    } catch (const nn::NnError& e) {
      std::fprintf(stderr, "arbor: warning: rollout generation %d is unusable: %s\n",
                   it->generation, e.what());
    }
  }
  return std::nullopt;
}

// AlphaGo's value net: z regressed on the value positions (the policy loss
// off), its held-out mean squared error against predicting the training
// positions' mean z for every position and against the mean result of
// rollouts from each position (AlphaGo's comparison).
int value_train(selfplay::Store& store, const ExpertConfig& c) {
  const go::State start = start_of(c);
  const std::string role = "value";
  const std::vector<std::int64_t> train_ids =
      store.sample_ids(selfplay::kValueSource, selfplay::Split::kTrain);
  if (train_ids.empty())
    throw selfplay::StoreError("the store holds no value positions (run value-games first)");
  const auto train_samples = store.samples_by_id(train_ids);
  double mean = 0;
  for (const auto& t : train_samples) mean += t.z;
  mean /= static_cast<double>(train_samples.size());
  const auto held_out =
      store.samples_by_id(store.sample_ids(selfplay::kValueSource, selfplay::Split::kHeldOut));
  double mean_mse = 0;
  for (const auto& h : held_out) mean_mse += (h.z - mean) * (h.z - mean);
  if (!held_out.empty()) mean_mse /= static_cast<double>(held_out.size());

  std::optional<LoadedModel> latest = newest_of(store, start, role);
  std::unique_ptr<nn::PolicyValueNet<float>> fresh;
  nn::PolicyValueNet<float>* net = nullptr;
  if (latest) {
    net = latest->net.net.get();
  } else {
    fresh = std::make_unique<nn::PolicyValueNet<float>>(net_config_of(start, c.preset));
    Rng init(static_cast<std::uint64_t>(c.seed));
    fresh->init(init);
    net = fresh.get();
  }
  nn::OptimizerConfig oc;
  oc.kind = nn::optimizer_kind(c.optimizer);
  oc.lr.base = c.lr;
  nn::Optimizer opt =
      latest && latest->net.optimizer && latest->net.optimizer->config.kind == oc.kind
          ? latest->net.restore_optimizer(oc)
          : nn::Optimizer(oc, *net);
  selfplay::TrainConfig tc;
  tc.batch = c.batch;
  tc.l2 = c.l2;
  tc.policy_weight = 0.0f;
  Rng rng(static_cast<std::uint64_t>(c.seed) * 7919 + static_cast<std::uint64_t>(opt.steps()));
  const auto draw = [&](int n, Rng& r) {
    std::vector<selfplay::StoredSample> pick;
    for (int i = 0; i < n; ++i)
      pick.push_back(train_samples[r.uniform(static_cast<std::uint32_t>(train_samples.size()))]);
    return pick;
  };
  std::vector<selfplay::TrainingLog> logs;
  selfplay::PolicyAccuracy acc;
  const int every = c.eval_every > 0 ? c.eval_every : c.steps;
  for (int done = 0; done < c.steps;) {
    tc.steps = std::min(every, c.steps - done);
    const auto r = selfplay::train_on(start, draw, *net, opt, tc, rng, 0);
    logs.insert(logs.end(), r.logs.begin(), r.logs.end());
    done += tc.steps;
    acc = selfplay::policy_accuracy(start, held_out, *net);
    std::printf("value-train: step %ld, value loss %.4f, held-out MSE %.4f\n",
                static_cast<long>(opt.steps()), r.last.value, acc.value_mse);
    std::fflush(stdout);
  }
  std::ostringstream metrics;
  metrics << "mse=" << acc.value_mse << " mean_mse=" << mean_mse << " held_out=" << held_out.size()
          << " train_positions=" << train_samples.size();
  std::string against_rollouts;
  if (c.rollouts > 0 && !held_out.empty()) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::optional<nn::LinearPolicy> policy = newest_rollout_policy(store, start);
    const auto seed = static_cast<std::uint64_t>(c.seed);
    const double mse =
        policy ? selfplay::rollout_value_mse(
                     start, held_out, PolicyRollout<nn::LinearPolicy>{&*policy}, c.rollouts, seed)
               : selfplay::rollout_value_mse(start, held_out, RandomRollout{}, c.rollouts, seed);
    metrics << " rollout_mse=" << mse << " rollouts=" << c.rollouts;
    char text[200];
    std::snprintf(
        text, sizeof text, ", %.4f for the mean of %d rollouts %s (%.1f s)", mse, c.rollouts,
        policy ? "of the fast rollout policy" : "of uniform random play (no rollout policy yet)",
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    against_rollouts = text;
  }
  const std::string path = write_model(store, *net, &opt, next_generation(store, role), c.db, start,
                                       false, metrics.str(), logs, role)
                               .path;
  std::printf(
      "value-train: %s; held-out MSE %.4f against %.4f for the training mean (%.3f)%s, over %zu "
      "positions (%zu trained on)\n",
      path.c_str(), acc.value_mse, mean_mse, mean, against_rollouts.c_str(), held_out.size(),
      train_samples.size());
  return 0;
}

enum class Step {
  kExpertGames,
  kImportSgf,
  kSlTrain,
  kRolloutTrain,
  kRlPolicy,
  kValueGames,
  kValueTrain
};

Command make(CLI::App& parent, const char* name, const char* help, Step step) {
  CLI::App* app = add_subcommand(parent, name, help);
  auto cfg = std::make_shared<ExpertConfig>();
  auto o = std::make_shared<Options>(*app);
  o->add("db", &cfg->db, "The run's SQLite store (created if missing)");
  o->add("size", &cfg->size, "Go board size", go::kMinSize, go::kMaxSize);
  o->add("seed", &cfg->seed, "Seed", 0, std::numeric_limits<std::int64_t>::max());
  if (step == Step::kExpertGames) {
    o->add("engine", &cfg->engine,
           "The expert's GTP command line; {game} and {level} are replaced per game");
    o->add("levels", &cfg->levels, "Levels for {level}, used in turn (e.g. 8,9,10)");
    o->add("games", &cfg->games, "Games to add", 1, 10'000'000);
    o->add("random-moves", &cfg->random_moves, "Random opening moves before the expert plays", 0,
           100);
    o->add("move-timeout", &cfg->move_timeout, "Seconds the engine may take for one answer", 0.1,
           1e5);
    o->add("sgf-dir", &cfg->sgf_dir, "Also write each game as SGF here");
  } else if (step == Step::kImportSgf) {
    o->add("path", &cfg->path, "An SGF file or a directory searched for *.sgf");
  } else if (step == Step::kValueGames) {
    o->add("games", &cfg->games, "Games to add (one position each)", 1, 10'000'000);
  } else if (step == Step::kRlPolicy) {
    o->add("iterations", &cfg->iterations, "REINFORCE steps, each on a batch of games", 1,
           100'000'000);
    o->add("games", &cfg->games_per_iteration, "Games per step", 1, 100000);
    o->add("save-every", &cfg->save_every,
           "Save a generation (and add it to the opponents) every this many steps (0: at the end)",
           0, 100'000'000);
    o->add("eval-games", &cfg->eval_games, "Games against the SL policy at the end", 0, 1000000);
    o->add("baseline", &cfg->baseline, "Subtracted from z", {"mean", "none"});
    o->add("optimizer", &cfg->optimizer, "Optimizer", {"sgd", "adam"});
    o->add("lr", &cfg->lr, "Learning rate", 1e-8, 10.0);
    o->add("l2", &cfg->l2, "L2 coefficient", 0.0, 1.0);
  } else if (step == Step::kRolloutTrain) {
    o->add("epochs", &cfg->epochs, "Passes over the training positions", 1, 100000);
    o->add("lr", &cfg->rollout_lr, "SGD step size", 1e-6, 10.0);
    o->add("eval-positions", &cfg->eval_positions, "Held-out positions evaluated (0: all)", 0,
           100'000'000);
  } else {
    o->add("preset", &cfg->preset, "Net preset of a new net", {"tiny", "small", "medium"});
    o->add("steps", &cfg->steps, "Training steps", 1, 100'000'000);
    o->add("batch", &cfg->batch, "Batch size", 1, 65536);
    o->add("optimizer", &cfg->optimizer, "Optimizer", {"sgd", "adam"});
    o->add("lr", &cfg->lr, "Learning rate", 1e-8, 10.0);
    o->add("l2", &cfg->l2, "L2 coefficient", 0.0, 1.0);
    o->add("eval-every", &cfg->eval_every,
           "Held-out accuracy every this many steps (0: at the end)", 0, 100'000'000);
    o->add("eval-positions", &cfg->eval_positions, "Held-out positions evaluated (0: all)", 0,
           100'000'000);
    if (step == Step::kValueTrain)
      o->add("rollouts", &cfg->rollouts,
             "Rollouts of the fast rollout policy per held-out position, for the rollout-only "
             "estimate the value net is set against (0: none)",
             0, 1'000'000);
  }
  return {app, [=] {
            o->resolve();
            if (o->print_config_if_requested()) return 0;
            return run_reporting_errors(name_of(*app), [&] {
              try {
                auto store = open_run(cfg->db, go_of(*cfg));
                switch (step) {
                  case Step::kExpertGames:
                    return expert_games(*store, *cfg);
                  case Step::kImportSgf:
                    return import_sgf(*store, *cfg);
                  case Step::kSlTrain:
                    return sl_train(*store, *cfg);
                  case Step::kRolloutTrain:
                    return rollout_train(*store, *cfg);
                  case Step::kRlPolicy:
                    return rl_policy(*store, *cfg);
                  case Step::kValueGames:
                    return value_games(*store, *cfg);
                  case Step::kValueTrain:
                    return value_train(*store, *cfg);
                }
                return 2;
              } catch (const gtp::EngineFailure& e) {
                std::fprintf(stderr, "arbor %s: error: %s\n", name_of(*app).c_str(), e.what());
                return 1;
              }
            });
          }};
}

}  // namespace

Command add_expert_games_command(CLI::App& parent) {
  return make(parent, "expert-games",
              "AlphaGo's supervised data: a GTP engine (GNU Go) plays itself; every move stored",
              Step::kExpertGames);
}
Command add_import_sgf_command(CLI::App& parent) {
  return make(parent, "import-sgf", "Store the games of an SGF collection as expert data",
              Step::kImportSgf);
}
Command add_rollout_train_command(CLI::App& parent) {
  return make(parent, "rollout-train",
              "Train the fast rollout policy (a linear softmax over local features) on the "
              "expert data",
              Step::kRolloutTrain);
}
Command add_rl_policy_command(CLI::App& parent) {
  return make(parent, "rl-policy",
              "AlphaGo's RL policy: REINFORCE from games against earlier versions of itself",
              Step::kRlPolicy);
}
Command add_value_games_command(CLI::App& parent) {
  return make(parent, "value-games",
              "The value net's data: SL moves, one random move, RL to the end; one position a "
              "game",
              Step::kValueGames);
}
Command add_value_train_command(CLI::App& parent) {
  return make(parent, "value-train",
              "Train the value net on the value positions; reports held-out MSE",
              Step::kValueTrain);
}
Command add_sl_train_command(CLI::App& parent) {
  return make(parent, "sl-train",
              "Train the SL policy net on the expert data; reports held-out top-1 accuracy",
              Step::kSlTrain);
}

}  // namespace arbor::cli
