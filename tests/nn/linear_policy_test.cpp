// The linear softmax policy: probabilities by hand, the SGD step against a
// finite-difference gradient, learning a planted rule, and the checked file.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/rng.h"
#include "engine/rollout.h"
#include "games/go/state.h"
#include "nn/linear_policy.h"
#include "nn/net_config.h"
#include "tests/support/process.h"

namespace arbor::nn {
namespace {

Candidates three_moves() {
  Candidates c;
  c.add(std::vector<int>{0, 2});
  c.add(std::vector<int>{1});
  c.add(std::vector<int>{});
  return c;
}

TEST(LinearPolicy, ProbabilitiesAreTheSoftmaxOfSummedWeights) {
  LinearPolicy p(3);
  p.weights()[0] = 0.5f;
  p.weights()[1] = -1.0f;
  p.weights()[2] = 1.0f;
  std::vector<float> probs;
  p.probabilities(three_moves(), probs);
  const double e0 = std::exp(1.5), e1 = std::exp(-1.0), e2 = 1.0;
  EXPECT_NEAR(probs[0], e0 / (e0 + e1 + e2), 1e-6);
  EXPECT_NEAR(probs[1], e1 / (e0 + e1 + e2), 1e-6);
  EXPECT_NEAR(probs[2], e2 / (e0 + e1 + e2), 1e-6);
  EXPECT_EQ(p.best(three_moves()), 0);
}

TEST(LinearPolicy, SgdStepFollowsTheLogLossGradient) {
  LinearPolicy p(3);
  p.weights()[0] = 0.3f;
  p.weights()[1] = 0.2f;
  p.weights()[2] = -0.4f;
  const auto loss = [&](const LinearPolicy& q) {
    std::vector<float> probs;
    q.probabilities(three_moves(), probs);
    return -std::log(static_cast<double>(probs[1]));
  };
  std::vector<double> numeric(3);
  for (int f = 0; f < 3; ++f) {
    LinearPolicy up = p, down = p;
    up.weights()[static_cast<std::size_t>(f)] += 1e-3f;
    down.weights()[static_cast<std::size_t>(f)] -= 1e-3f;
    numeric[static_cast<std::size_t>(f)] = (loss(up) - loss(down)) / 2e-3;
  }
  LinearPolicy stepped = p;
  const double l = stepped.sgd_step(three_moves(), 1, 0.1f);
  EXPECT_NEAR(l, loss(p), 1e-6);
  for (int f = 0; f < 3; ++f)
    EXPECT_NEAR((p.weights()[static_cast<std::size_t>(f)] -
                 stepped.weights()[static_cast<std::size_t>(f)]) /
                    0.1,
                numeric[static_cast<std::size_t>(f)], 1e-3);
}

// Positions of 10 random candidates with random features; the chosen one
// always carries feature 0. SGD finds the rule.
TEST(LinearPolicy, LearnsAPlantedRule) {
  Rng rng(4);
  LinearPolicy p(50);
  const auto make = [&](int* target) {
    Candidates c;
    *target = static_cast<int>(rng.uniform(10));
    for (int i = 0; i < 10; ++i) {
      std::vector<int> ids{1 + static_cast<int>(rng.uniform(49)),
                           1 + static_cast<int>(rng.uniform(49))};
      if (i == *target) ids.push_back(0);
      c.add(ids);
    }
    return c;
  };
  for (int step = 0; step < 2000; ++step) {
    int target = 0;
    const Candidates c = make(&target);
    p.sgd_step(c, target, 0.1f);
  }
  int hits = 0;
  for (int k = 0; k < 200; ++k) {
    int target = 0;
    hits += p.best(make(&target)) == target ? 1 : 0;
  }
  EXPECT_GE(hits, 195);
}

// AlphaGo-style search without a rollout file plays uniform random
// playouts: the same ones, draw for draw, as the plain random rollout.
TEST(LinearPolicy, ARolloutWithoutAPolicyIsTheRandomPlayout) {
  go::State s(9);
  s.apply(s.parse_action("E5").value());
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    Rng a(seed), b(seed);
    EXPECT_EQ(PolicyRollout<nn::LinearPolicy>{}(s, a), RandomRollout{}(s, b)) << seed;
    EXPECT_EQ(a.next(), b.next()) << seed;
  }
}

TEST(LinearPolicy, FileRoundTripsAndRefusesDamage) {
  testing::TempDir dir;
  const std::string path = dir.file("p.arblin");
  LinearPolicy p(5);
  for (int i = 0; i < 5; ++i)
    p.weights()[static_cast<std::size_t>(i)] = 0.25f * static_cast<float>(i) - 0.3f;
  p.save(path, "go 9x9 v1");
  const LinearPolicy q = LinearPolicy::load(path, "go 9x9 v1");
  ASSERT_EQ(q.num_features(), 5);
  for (int i = 0; i < 5; ++i)
    EXPECT_EQ(q.weights()[static_cast<std::size_t>(i)], p.weights()[static_cast<std::size_t>(i)]);
  const auto message = [&](const std::string& file, const std::string& tag) {
    try {
      LinearPolicy::load(file, tag);
    } catch (const NnError& e) {
      return std::string(e.what());
    }
    return std::string("loaded");
  };
  EXPECT_NE(message(path, "go 19x19 v1").find("for 'go 9x9 v1'"), std::string::npos);
  std::string bytes;
  {
    std::ifstream f(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(f), {});
  }
  std::string flipped = bytes;
  flipped[20] ^= 1;
  std::ofstream(dir.file("flipped"), std::ios::binary) << flipped;
  EXPECT_NE(message(dir.file("flipped"), "go 9x9 v1").find("damaged"), std::string::npos);
  std::ofstream(dir.file("short"), std::ios::binary) << bytes.substr(0, 12);
  EXPECT_NE(message(dir.file("short"), "go 9x9 v1").find("not a rollout policy"),
            std::string::npos);
  EXPECT_NE(message(dir.file("missing"), "go 9x9 v1").find("cannot open"), std::string::npos);
}

}  // namespace
}  // namespace arbor::nn
