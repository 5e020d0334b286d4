// The Stratego-lite bots: no decision depends on what the bot may not see
// (the same observation with the hidden ranks dealt differently gives the
// same move), the searches take a flag that every consistent deal puts in
// reach, also when only the setups' rule says where it is, and the ladder's
// first step holds at a reduced size.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <set>

#include "cli/stratego_match.h"
#include "cli/stratego_players.h"
#include "cli/zero_run.h"
#include "nn/optimizer.h"
#include "nn/weight_file.h"
#include "selfplay/store.h"
#include "selfplay/trainer.h"
#include "tests/support/process.h"

namespace arbor::cli {
namespace {

using stratego::State;

std::vector<State> positions(State::Setups setups) {
  std::vector<State> out;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    Rng rng(seed);
    State s = State::random(rng, setups);
    ActionList moves;
    for (int ply = 0; ply < static_cast<int>(4 * seed) && !s.is_terminal(); ++ply) {
      s.legal_actions(moves);
      s.apply(moves[rng.uniform(static_cast<std::uint32_t>(moves.size()))]);
    }
    if (!s.is_terminal()) out.push_back(s);
  }
  return out;
}

// A freshly drawn net on Stratego's observation planes and moves.
nn::PolicyValueNet<float> stratego_net(int blocks, std::uint64_t seed) {
  nn::NetConfig c;
  c.input_planes = State::kPlanes;
  c.height = c.width = stratego::kSize;
  c.num_actions = stratego::kCells * stratego::kCells;
  c.blocks = blocks;
  c.channels = 16;
  nn::PolicyValueNet<float> net(c);
  Rng rng(seed);
  net.init(rng);
  return net;
}

// An untrained net's file, for the learned bots: what they decide from
// must still be what they see.
std::string untrained_net(const testing::TempDir& dir) {
  const nn::PolicyValueNet<float> net = stratego_net(2, 7);
  const std::string path = dir.file("stratego.arbnn");
  nn::save_net(path, net, tag_of(State{}));
  return path;
}

TEST(StrategoBots, DecisionsDependOnlyOnTheObservation) {
  const testing::TempDir dir;
  const std::string model = untrained_net(dir);
  // A conduct belief that weighs ranks unevenly, for the bots marked "*".
  const std::string belief = dir.file("belief.txt");
  {
    stratego::ConductBelief::Table table;
    Rng rng(3);
    for (auto& row : table)
      for (double& x : row) x = 0.1 + rng.uniform_double();
    std::ofstream out(belief);
    stratego::ConductBelief(table).save(out);
  }
  for (const auto setups : {State::Setups::kUniform, State::Setups::kGuarded}) {
    for (const char* kind : {"random", "greedy", "pimc", "ismcts", "pimc+", "ismcts+", "pimc*",
                             "ismcts*", "isnet", "isnet*", "net"}) {
      for (const State& s : positions(setups)) {
        const int me = s.to_move();
        Rng rng(99);
        // The enemy's hidden ranks dealt anew, as the setups could have put them.
        const State other = State::deal(s.observation(me), rng, setups);
        ASSERT_EQ(other.observation(me), s.observation(me));
        StrategoBotSettings cfg;
        cfg.kind = kind;
        // "+": with the belief that reads the enemy's last move.
        if (cfg.kind.back() == '+') cfg.kind.pop_back(), cfg.stillness = 1;
        if (cfg.kind.back() == '*') cfg.kind.pop_back(), cfg.belief = belief;
        cfg.playouts = 300;
        cfg.seed = 5;
        cfg.setups = setups;
        cfg.model = model;
        auto a = make_stratego_bot(cfg), b = make_stratego_bot(cfg);
        EXPECT_EQ(a->choose(s.observation(me)), b->choose(other.observation(me))) << kind;
      }
    }
  }
}

TEST(StrategoBots, SearchesTakeAFlagEveryDealPutsInReach) {
  // Blue's only unmoved piece left is on d4, so every deal makes it the
  // Flag (Blue's Bomb is gone); Red's Scout on d2 can reach it.
  State s = State::from_board(
      "b3 . . . . . "
      ". . . . . . "
      ". ~ . bF ~ . "
      ". ~ . . ~ . "
      ". . . r2 . . "
      "rM . . . . rF");
  // Make Blue's Miner a moved piece: Blue shuttles it once while Red waits.
  s.apply(*s.parse_action("a1-b1"));
  s.apply(*s.parse_action("a6-b6"));
  const testing::TempDir dir;
  const std::string model = untrained_net(dir);
  for (const char* kind : {"greedy", "pimc", "ismcts", "isnet"}) {
    StrategoBotSettings cfg;
    cfg.kind = kind;
    cfg.playouts = 400;
    cfg.model = model;
    auto bot = make_stratego_bot(cfg);
    EXPECT_EQ(s.action_to_string(bot->choose(s.observation(0))), "d2-d4") << kind;
    // The searchers of one tree know they have won: their root value, a
    // value target's other half, is the win the most visited move takes.
    if (std::string(kind) == "ismcts" || std::string(kind) == "isnet")
      EXPECT_GT(bot->last_root_value(), 0.8) << kind;
    else
      EXPECT_EQ(bot->last_root_value(), 0.0) << kind;
  }
}

TEST(StrategoBots, SearchesKnowWhereAGuardedSetupHidesTheFlag) {
  // Blue's unmoved pieces are on c6, which had the Miner in front of it at
  // the start, and a5, on the front row: each holds the Flag in half the
  // uniform deals, but a guarded setup can only have put it on c6. Both
  // Scouts can attack one of them.
  State s = State::from_board(
      ". . bF . . . "
      "b2 . b3 . . . "
      ". ~ . . ~ . "
      ". ~ . . ~ . "
      ". . . . . . "
      "r2 . r2 . . rF");
  s.apply(*s.parse_action("a1-a2"));
  s.apply(*s.parse_action("c5-d5"));  // the Miner steps aside
  for (const char* kind : {"pimc", "ismcts"}) {
    StrategoBotSettings cfg;
    cfg.kind = kind;
    cfg.playouts = 400;
    cfg.setups = State::Setups::kGuarded;
    auto bot = make_stratego_bot(cfg);
    EXPECT_EQ(s.action_to_string(bot->choose(s.observation(0))), "c1-c6") << kind;
  }
}

TEST(StrategoBots, TheOracleTakesTheFlagNoObservationCanTellFromTheBomb) {
  // Blue's unmoved pieces are a6 and c6, its Bomb and Flag in either order:
  // every deal puts the Flag on each half the time, and the Marshal on b6
  // wins on the Flag and dies on the Bomb. The oracle sees which is which.
  for (const auto& [board, flag_move] : std::vector<std::pair<const char*, const char*>>{
           {"bB rM bF . . b3 ", "b6-c6"}, {"bF rM bB . . b3 ", "b6-a6"}}) {
    State s = State::from_board(std::string(board) +
                                ". . . . . . "
                                ". ~ . . ~ . "
                                ". ~ . . ~ . "
                                ". . . . . . "
                                "r2 . . . . rF");
    s.apply(*s.parse_action("a1-b1"));
    s.apply(*s.parse_action("f6-f5"));  // the Miner moves: not the Flag
    StrategoBotSettings cfg;
    cfg.kind = "oracle";
    cfg.playouts = 400;
    OracleStrategoBot oracle(cfg);
    EXPECT_EQ(s.action_to_string(oracle.choose(s)), flag_move);
  }
  EXPECT_THROW(make_stratego_bot({.kind = "oracle"}), ConfigError);  // not a player
  const auto m = testing::run_process({ARBOR_BINARY, "match", "--game", "stratego", "--black",
                                       "oracle:40", "--white", "pimc:40", "--games", "2"});
  ASSERT_EQ(m.exit_code, 0) << m.err;
  EXPECT_NE(m.out.find("a (oracle:40) against b (pimc:40)"), std::string::npos) << m.out;
}

// The learned rung of the ladder at a tiny budget, as tools/stratego_ladder
// plays it; and the nets' files checked before any game.
TEST(StrategoBots, TheLearnedSearcherPlaysTheLadderAndRefusesABadNet) {
  const testing::TempDir dir;
  const std::string model = untrained_net(dir);
  const auto m = testing::run_process({ARBOR_BINARY, "match", "--game", "stratego", "--black",
                                       "isnet:playouts=30,model=" + model, "--white", "pimc:30",
                                       "--games", "2", "--setups", "guarded"});
  ASSERT_EQ(m.exit_code, 0) << m.err;
  EXPECT_NE(m.out.find("score "), std::string::npos) << m.out;
  const auto alone =
      testing::run_process({ARBOR_BINARY, "match", "--game", "stratego", "--black",
                            "net:model=" + model, "--white", "random", "--games", "2"});
  ASSERT_EQ(alone.exit_code, 0) << alone.err;
  // The leaf value mixed with rollouts, and budgets by time.
  const auto mixed = testing::run_process({ARBOR_BINARY, "match", "--game", "stratego", "--black",
                                           "isnet:ms=5,lambda=0.5,model=" + model, "--white",
                                           "pimc:ms=5", "--games", "2"});
  ASSERT_EQ(mixed.exit_code, 0) << mixed.err;
  StrategoBotSettings cfg;
  cfg.kind = "isnet";
  EXPECT_THROW(make_stratego_bot(cfg), ConfigError);  // no model
  // A net for another game's planes is refused by name.
  nn::NetConfig c;
  c.input_planes = 4;
  c.height = c.width = 3;
  c.num_actions = 9;
  nn::PolicyValueNet<float> other(c);
  const std::string wrong = dir.file("tictactoe.arbnn");
  nn::save_net(wrong, other, tag_of(tictactoe::State{}));
  const auto refused =
      testing::run_process({ARBOR_BINARY, "match", "--game", "stratego", "--black",
                            "isnet:model=" + wrong, "--white", "random", "--games", "2"});
  EXPECT_NE(refused.exit_code, 0);
  EXPECT_NE(refused.err.find("model"), std::string::npos) << refused.err;
}

// A budget by time (ms=) sets the length of every searcher's search: one
// few iterations by count, many in 20 ms.
TEST(StrategoBots, TimeBudgetsSetTheSearchersLength) {
  const testing::TempDir dir;
  const std::string model = untrained_net(dir);
  const State s = positions(State::Setups::kGuarded).front();
  for (const char* kind : {"ismcts", "isnet"}) {
    StrategoBotSettings cfg;
    cfg.kind = kind;
    cfg.model = model;
    cfg.playouts = 3;
    const auto iterations = [&](double seconds) {
      cfg.seconds = seconds;
      auto bot = make_stratego_bot(cfg);
      bot->choose(s.observation(s.to_move()));
      long n = 0;
      for (const auto& [a, v] : bot->last_visits()) n += v;
      return n;
    };
    EXPECT_LE(iterations(0), 3) << kind;
    EXPECT_GT(iterations(0.02), 30) << kind;
  }
}

// Self-play's exploration: explore=K draws the first K plies' moves by the
// root visits (so seeds differ where the most visited move does not), and
// isnet's root noise moves its visits.
TEST(StrategoBots, SelfPlayExplorationDrawsEarlyMovesAndNoisesTheRoot) {
  const testing::TempDir dir;
  const std::string model = untrained_net(dir);
  Rng setup(5);
  const State s = State::random(setup, State::Setups::kGuarded);
  for (const char* kind : {"ismcts", "isnet"}) {
    StrategoBotSettings cfg;
    cfg.kind = kind;
    cfg.model = model;
    cfg.playouts = 200;
    std::set<Action> drawn, greedy;
    for (std::uint64_t seed = 1; seed <= 12; ++seed) {
      cfg.seed = seed;
      for (int explore : {0, 4}) {
        cfg.explore_plies = explore;
        auto bot = make_stratego_bot(cfg);
        const Action a = bot->choose(s.observation(s.to_move()));
        int most = -1, of_a = 0;
        Action best = kNoAction;
        for (const auto& [b, v] : bot->last_visits()) {
          if (v > most) most = v, best = b;
          if (b == a) of_a = v;
        }
        EXPECT_GT(of_a, 0) << kind;  // a move the search tried
        if (explore == 0) {
          EXPECT_EQ(a, best) << kind;
          greedy.insert(a);
        } else {
          drawn.insert(a);
        }
      }
    }
    EXPECT_GT(drawn.size(), greedy.size()) << kind;
  }
  StrategoBotSettings cfg;
  cfg.kind = "isnet";
  cfg.model = model;
  cfg.playouts = 200;
  const auto visits = [&](double noise) {
    cfg.root_noise = noise;
    auto bot = make_stratego_bot(cfg);
    bot->choose(s.observation(s.to_move()));
    return bot->last_visits();
  };
  EXPECT_EQ(visits(0), visits(0));
  EXPECT_NE(visits(0), visits(0.5));
}

// The learning data of `arbor match --store`: each stored game replays from
// the armies its seed deals to the result stored; each sample's policy is
// the searcher's root visits over legal moves and its z the outcome for its
// mover; and a small net fits a handful of games' targets (its policy's
// first choice and its value) almost exactly.
TEST(StrategoLearning, StoredGamesReplayAndATinyNetFitsTheirTargets) {
  const testing::TempDir dir;
  const std::string db = dir.file("stratego.sqlite");
  StrategoMatchConfig match{"ismcts:60", "ismcts:60", 4, 60, 3, true, db};
  run_stratego_match(match);
  auto store = selfplay::open_store(db);
  EXPECT_EQ(store->run()->rules, "setups=guarded");
  EXPECT_EQ(store->game_count(selfplay::kStrategoSource), 4);
  const auto ids = store->sample_ids(selfplay::kStrategoSource, selfplay::Split::kAll);
  ASSERT_GT(ids.size(), 40u);
  const std::vector<selfplay::StoredSample> samples = store->samples_by_id(ids);
  std::set<std::uint64_t> seeds;
  double agreement = 0;  // the searches' values against the outcomes
  for (const selfplay::StoredSample& sample : samples) {
    seeds.insert(sample.game_seed);
    const State position = selfplay::replay(stratego_game_start(sample.game_seed), sample.moves);
    State end = selfplay::replay(position, sample.later_moves);
    ASSERT_TRUE(end.is_terminal());
    const float z = end.winner() < 0 ? 0.0f : end.winner() == position.to_move() ? 1.0f : -1.0f;
    EXPECT_EQ(sample.z, z);
    EXPECT_LE(std::abs(sample.root_value), 1.0f);
    agreement += sample.root_value * z;
    float mass = 0;
    for (const auto& [a, p] : sample.policy) {
      EXPECT_TRUE(position.is_legal(a));
      mass += p;
    }
    EXPECT_NEAR(mass, 1.0f, 1e-5f);
  }
  EXPECT_EQ(seeds.size(), 2u);  // pairs of games share their armies
  // The stored root values are the searches' own, which lean towards the
  // outcome the game then had.
  EXPECT_GT(agreement / static_cast<double>(samples.size()), 0.1);
  // Overfit: the net learns these targets, positions rebuilt from the seeds.
  nn::PolicyValueNet<float> net = stratego_net(1, 11);
  const nn::NetConfig& c = net.config();
  Rng rng(11);
  nn::OptimizerConfig oc;
  oc.kind = nn::OptimizerKind::kAdam;
  oc.lr.base = 3e-3;
  nn::Optimizer opt(oc, net);
  selfplay::TrainConfig tc;
  // The sanitizer (Debug) build trains a few steps for the code path and
  // leaves the fit to the Release build.
#ifdef NDEBUG
  tc.steps = 200;
#else
  tc.steps = 10;
#endif
  tc.batch = static_cast<int>(samples.size());
  tc.l2 = 0;
  tc.augment = false;  // the targets as stored: the mirror is checked below
  const selfplay::DealtStart<State> dealt(stratego_game_start);
  selfplay::train_on(
      dealt, [&](int, Rng&) { return samples; }, net, opt, tc, rng, 0);
  // In inference mode, as a search uses it: the policy's divergence from
  // the visit shares (KL, nats) and the value's squared error.
  nn::TrainingBatch batch;
  selfplay::fill_batch(dealt, samples, false, rng, batch, c);
  const auto n = static_cast<std::size_t>(batch.size);
  nn::Buffer<float> logits(n * static_cast<std::size_t>(c.num_actions)), values(n);
  net.forward(batch.inputs, batch.size, logits, values, false);
  double kl = 0, mse = 0, kl_uniform = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t row = i * static_cast<std::size_t>(c.num_actions);
    double top = -1e30, total = 0;
    int legal = 0;
    for (int a = 0; a < c.num_actions; ++a)
      if (batch.legal[row + a]) top = std::max<double>(top, logits[row + a]), ++legal;
    for (int a = 0; a < c.num_actions; ++a)
      if (batch.legal[row + a]) total += std::exp(logits[row + a] - top);
    for (int a = 0; a < c.num_actions; ++a) {
      const double p = batch.policy[row + a];
      if (p <= 0) continue;
      kl += p * (std::log(p) - (logits[row + a] - top - std::log(total))) / static_cast<double>(n);
      kl_uniform += p * (std::log(p) + std::log(legal)) / static_cast<double>(n);
    }
    mse += (values[i] - batch.value[i]) * (values[i] - batch.value[i]) / static_cast<double>(n);
  }
  // Positions seen with different outcomes (a pair's first plies, from the
  // same armies) keep the variance of their outcomes: no net does better.
  std::map<std::vector<float>, std::vector<float>> outcomes;
  const auto width = static_cast<std::ptrdiff_t>(c.input_size());
  for (std::size_t i = 0; i < n; ++i) {
    const auto first = batch.inputs.begin() + static_cast<std::ptrdiff_t>(i) * width;
    outcomes[std::vector<float>(first, first + width)].push_back(batch.value[i]);
  }
  double floor = 0;
  for (const auto& [planes, zs] : outcomes) {
    double mean = 0;
    for (float z : zs) mean += z / static_cast<double>(zs.size());
    for (float z : zs) floor += (z - mean) * (z - mean) / static_cast<double>(n);
  }
  EXPECT_GT(outcomes.size(), n / 2);
#ifdef NDEBUG
  EXPECT_LT(kl, 0.1 * kl_uniform) << kl << " nats, uniform priors " << kl_uniform;
  EXPECT_LT(mse, floor + 0.01) << "the floor " << floor;
#endif
  // Augmented, as training draws them: each row is its position or the
  // position's left-right mirror, the planes and the visit shares moved
  // alike (column c to 5 - c), and both are drawn.
  nn::TrainingBatch augmented;
  selfplay::fill_batch(dealt, samples, true, rng, augmented, c);
  const auto mirror_cell = [](int cell) { return cell / 6 * 6 + 5 - cell % 6; };
  std::size_t mirrored = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto row_of = [&](const nn::TrainingBatch& b) {
      const auto first = b.inputs.begin() + static_cast<std::ptrdiff_t>(i) * width;
      return std::vector<float>(first, first + width);
    };
    const std::vector<float> plain = row_of(batch), got = row_of(augmented);
    std::vector<float> image(plain.size());
    for (int p = 0; p < c.input_planes; ++p)
      for (int cell = 0; cell < 36; ++cell)
        image[static_cast<std::size_t>(p * 36 + mirror_cell(cell))] =
            plain[static_cast<std::size_t>(p * 36 + cell)];
    ASSERT_TRUE(got == plain || got == image) << "row " << i;
    if (got == plain) continue;
    ++mirrored;
    const std::size_t row = i * static_cast<std::size_t>(c.num_actions);
    for (int a = 0; a < c.num_actions; ++a) {
      const int b = mirror_cell(a / 36) * 36 + mirror_cell(a % 36);
      ASSERT_EQ(augmented.policy[row + static_cast<std::size_t>(b)], batch.policy[row + a]);
      ASSERT_EQ(augmented.legal[row + static_cast<std::size_t>(b)], batch.legal[row + a]);
    }
    EXPECT_EQ(augmented.value[i], batch.value[i]);
  }
  EXPECT_GT(mirrored, n / 4);
  EXPECT_LT(mirrored, n - n / 4);
  // Other setups cannot be dealt again from a seed: refused.
  StrategoMatchConfig uniform = match;
  uniform.guarded_setups = false;
  EXPECT_THROW(run_stratego_match(uniform), ConfigError);
}

// A net of the 32 observation planes grows into the set with the Flag
// squares: zero weights on the two new planes, so the same answers on every
// position, and `arbor train --features observation-flags` trains it so.
TEST(StrategoLearning, ANetOfTheObservationGrowsIntoTheFlagSquaresAndAnswersAlike) {
  nn::PolicyValueNet<float> narrow = stratego_net(2, 5);
  const auto wide = nn::with_input_planes(narrow, State::kPlanesWithFlags);
  ASSERT_EQ(wide->config().input_planes, State::kPlanesWithFlags);
  const std::vector<State> boards = positions(State::Setups::kGuarded);
  ASSERT_GE(boards.size(), 4u);
  const auto n = static_cast<int>(boards.size());
  const auto answers = [&](nn::PolicyValueNet<float>& net) {
    const int planes = net.config().input_planes;
    const auto width = static_cast<std::size_t>(planes * stratego::kCells);
    nn::Buffer<float> in(static_cast<std::size_t>(n) * width);
    for (std::size_t i = 0; i < boards.size(); ++i)
      boards[i].encode_as(planes, std::span<float>(in.data() + i * width, width));
    nn::Buffer<float> logits(static_cast<std::size_t>(n * net.config().num_actions)), values(n);
    net.forward(in, n, logits, values, false);
    std::vector<float> out(logits.begin(), logits.end());
    out.insert(out.end(), values.begin(), values.end());
    return out;
  };
  const std::vector<float> before = answers(narrow), after = answers(*wide);
  ASSERT_EQ(before.size(), after.size());
  for (std::size_t i = 0; i < before.size(); ++i) ASSERT_NEAR(before[i], after[i], 1e-5f) << i;

  const testing::TempDir dir;
  const std::string db = dir.file("stratego.sqlite"), net = dir.file("narrow.arbnn");
  nn::save_net(net, narrow, tag_of(State{}));
  run_stratego_match({"ismcts:40", "ismcts:40", 2, 40, 5, true, db});
  const auto train = [&](const std::string& features) {
    return testing::run_process({ARBOR_BINARY, "train", "--game", "stratego", "--db", db,
                                 "--init-model", net, "--features", features, "--steps", "2",
                                 "--batch", "8"});
  };
  const auto grown = train("observation-flags");
  ASSERT_EQ(grown.exit_code, 0) << grown.err;
  const auto store = selfplay::open_store(db);
  const auto models = store->models("zero");
  // Generation 0 is the given net grown, generation 1 its training.
  ASSERT_EQ(models.size(), 2u);
  for (const auto& m : models) {
    EXPECT_EQ(nn::load_net(m.path).net->config().input_planes, State::kPlanesWithFlags)
        << "generation " << m.generation;
    if (m.generation == 0) {
      EXPECT_NE(m.metrics.find("input_planes=34 added"), std::string::npos) << m.metrics;
    }
  }
  // A net cannot shrink back, and another set's name is refused.
  for (const std::string bad : {"observation", "alphazero"}) {
    const auto refused = train(bad);
    EXPECT_NE(refused.exit_code, 0) << bad;
    EXPECT_NE(refused.err.find("features"), std::string::npos) << refused.err;
  }
}

// The shipped net (models/stratego-isnet.arbnn) loads as Stratego's and,
// searched or alone, beats a random player in seat-swapped pairs.
TEST(StrategoBots, TheShippedNetBeatsRandom) {
  const std::string model = std::string(ARBOR_MODELS_DIR) + "/stratego-isnet.arbnn";
  // The sanitizer (Debug) build plays the code paths; the Release build
  // checks the figures on 10 games each.
#ifdef NDEBUG
  const int games = 10;
#else
  const int games = 2;
#endif
  const double searched =
      run_stratego_match({"isnet:playouts=100,model=" + model, "random", games, 100, 5, true, ""});
  const double alone =
      run_stratego_match({"net:model=" + model, "random", games, 100, 5, true, ""});
#ifndef NDEBUG
  GTEST_SKIP() << "the figures are checked in the Release build";
#endif
  EXPECT_GE(searched, 0.9);
  EXPECT_GE(alone, 0.8);
}

TEST(StrategoBots, GreedyBeatsRandomInSeatSwappedPairs) {
  const double score = run_stratego_match({"greedy", "random", 60, 100, 3, false, ""});
  EXPECT_GT(score, 0.6);
}

TEST(StrategoBots, PlayShowsOnlyTheHumansSide) {
  const auto r = testing::run_process(
      {ARBOR_BINARY, "play", "--game", "stratego", "--engine", "greedy", "--seed", "4"},
      "z9-z8\nquit\n");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("?'"), std::string::npos) << r.out;  // Blue's hidden pieces
  EXPECT_NE(r.out.find("not a legal move: 'z9-z8'"), std::string::npos) << r.out;
  const auto m = testing::run_process({ARBOR_BINARY, "match", "--game", "stratego", "--black",
                                       "greedy", "--white", "random:5", "--games", "2"});
  ASSERT_EQ(m.exit_code, 0) << m.err;
  EXPECT_NE(m.out.find("a (greedy) against b (random:5)"), std::string::npos) << m.out;
}

TEST(StrategoBots, SearchersKeepTheirOwnExplorationUnlessOneIsGiven) {
  // SO-ISMCTS plays with c = 0.4 unless --c-uct (flag or file) says otherwise.
  const auto game = [](std::vector<std::string> extra) {
    std::vector<std::string> args = {ARBOR_BINARY, "play",   "--game",  "stratego",
                                     "--engine",   "ismcts", "--human", "none",
                                     "--playouts", "60",     "--seed",  "3"};
    args.insert(args.end(), extra.begin(), extra.end());
    const auto r = testing::run_process(args);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.out;
  };
  const std::string by_default = game({});
  EXPECT_EQ(by_default, game({"--c-uct", "0.4"}));
  EXPECT_NE(by_default, game({"--c-uct", "1.41421"}));
  testing::TempDir dir;
  const std::string file = dir.file("c.toml");
  std::ofstream(file) << "c-uct = 1.41421\n";
  EXPECT_EQ(game({"--config", file}), game({"--c-uct", "1.41421"}));
  // The match's bot specs the same way.
  const auto match = [](const std::string& spec) {
    const auto r =
        testing::run_process({ARBOR_BINARY, "match", "--game", "stratego", "--black", spec,
                              "--white", "pimc", "--games", "2", "--playouts", "60"});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.out.substr(0, r.out.find("a ("));  // the games, not the spec's name
  };
  EXPECT_EQ(match("ismcts"), match("ismcts:c=0.4"));
  EXPECT_EQ(match("ismcts"), match("ismcts:opponent=blind"));
  // IS-PUCT's c_puct is 1.0 unless its spec says otherwise.
  const std::string net = "model=" + std::string(ARBOR_MODELS_DIR) + "/stratego-isnet.arbnn";
  EXPECT_EQ(match("isnet:" + net), match("isnet:c=1.0," + net));
  EXPECT_NE(match("isnet:" + net), match("isnet:c=4," + net));
  const auto zero = testing::run_process({ARBOR_BINARY, "play", "--game", "stratego", "--engine",
                                          "ismcts", "--human", "none", "--c-uct", "0"});
  EXPECT_NE(zero.exit_code, 0);
  EXPECT_NE(zero.err.find("ismcts need --c-uct above 0"), std::string::npos) << zero.err;
}

TEST(StrategoBots, MatchSpecsTakeOptionsAndRefuseBadOnes) {
  const auto ok =
      testing::run_process({ARBOR_BINARY, "match", "--game", "stratego", "--black",
                            "pimc:playouts=60,deals=2,depth=4,rollout=random,c=0.5", "--white",
                            "ismcts:40", "--games", "2", "--setups", "guarded"});
  ASSERT_EQ(ok.exit_code, 0) << ok.err;
  EXPECT_NE(ok.out.find("a (pimc:playouts=60,deals=2,depth=4,rollout=random,c=0.5) against b "
                        "(ismcts:40)"),
            std::string::npos)
      << ok.out;
  for (const auto& [spec, message] : std::vector<std::pair<std::string, std::string>>{
           {"pimc:deals=x", "deals must be a positive number"},
           {"pimc:playouts=0", "playouts must be a positive number"},
           {"pimc:rollout=smart", "rollout is captures or random"},
           {"pimc:c=-1", "c must be a positive number"},
           {"ismcts:opponent=all", "opponent is sighted or blind"},
           {"ismcts:stillness=-1", "stillness must be a number >= 0"},
           {"isnet:lambda=2", "lambda is a number in [0, 1]"},
           {"pimc:ms=0", "ms must be a positive number"},
           {"pimc:deals=2,depth", "'depth' is not key=value"},
           {"pimc:foo=1", "no option 'foo'"},
           {"ismcts:belief=/nonexistent/belief.txt", "cannot read the belief table"},
           {"isnet:noise=2", "noise is a number in [0, 1]"},
           {"ismcts:12x", "the budget after ':' must be a positive number"}}) {
    const auto bad = testing::run_process({ARBOR_BINARY, "match", "--game", "stratego", "--black",
                                           spec, "--white", "greedy", "--games", "2"});
    EXPECT_NE(bad.exit_code, 0) << spec;
    EXPECT_NE(bad.err.find(message), std::string::npos) << spec << ": " << bad.err;
  }
}

}  // namespace
}  // namespace arbor::cli
