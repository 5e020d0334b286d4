// The multi-agent chapter's results, with exact measures: self-play finding
// the equilibria of matrix games and of Kuhn poker, NashConv computed by a
// best response over the whole game (no sampling), and Kuhn's value of
// -1/18 for the first player.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "rl/agents/equilibrium.h"
#include "rl/agents/independent_q.h"
#include "rl/agents/tabular.h"
#include "rl/envs/corridor_swap.h"
#include "rl/envs/kuhn_poker.h"
#include "rl/envs/matrix_games.h"
#include "rl/experiment_helpers.h"

namespace arbor::rl {
namespace {

std::vector<double> log10_of(const std::vector<double>& v) {
  std::vector<double> out;
  for (double x : v) out.push_back(std::log10(std::max(x, 1e-12)));
  return out;
}

std::vector<double> as_doubles(const std::vector<int>& v) { return {v.begin(), v.end()}; }

ExperimentReport matrix_games(const ExperimentConfig&) {
  constexpr int kIterations = 100000;
  ExperimentReport r;
  r.summary =
      "Fictitious play (Brown 1951) and regret-matching self-play (Hart & Mas-Colell 2000) on\n"
      "matching pennies, rock-paper-scissors and the prisoner's dilemma, " +
      std::to_string(kIterations) +
      " rounds from a pure start. NashConv of the average strategies, exact.\n"
      "Truth: the zero-sum games' only equilibrium is uniform (value 0); the dilemma's is to "
      "defect.";
  r.chart = {
      "Matrix games: self-play to equilibrium", "round", "log10 NashConv", {}, 0, 0, 720, 420};
  const MatrixGame games[] = {matching_pennies(), rock_paper_scissors(), prisoners_dilemma()};
  for (const MatrixGame& g : games) {
    const MatrixSolution fp = fictitious_play(g, kIterations, 1000);
    const MatrixSolution rm = regret_matching(g, kIterations, 1000);
    r.chart.series.push_back({"fictitious play, " + g.name,
                              as_doubles(fp.curve.iterations),
                              log10_of(fp.curve.nash_conv),
                              {},
                              {},
                              false});
    r.chart.series.push_back({"regret matching, " + g.name,
                              as_doubles(rm.curve.iterations),
                              log10_of(rm.curve.nash_conv),
                              {},
                              {},
                              false});
    const double bound = 0.01;
    r.checks.push_back(
        {"fictitious play NashConv, " + g.name, fp.curve.nash_conv.back(), 0, bound});
    r.checks.push_back(
        {"regret matching NashConv, " + g.name, rm.curve.nash_conv.back(), 0, bound});
  }
  const MatrixSolution fp = fictitious_play(matching_pennies(), kIterations, kIterations);
  r.checks.push_back({"fictitious play heads share, matching pennies", fp.row[0], 0.49, 0.51});
  curves_to_csv(r, "round");
  return r;
}

ExperimentReport kuhn_poker(const ExperimentConfig&) {
  constexpr int kIterations = 100000;
  const GameTree tree = kuhn_poker_tree();
  ExperimentReport r;
  r.summary =
      "Kuhn poker: vanilla CFR (Zinkevich et al. 2007; alternating and simultaneous updates) and "
      "full-width extensive-form\n"
      "fictitious play (Heinrich, Lanctot & Silver 2015), " +
      std::to_string(kIterations) +
      " iterations each from the uniform strategy. Exploitability (NashConv / 2) of the average\n"
      "strategy by an exact best response. Truth: the game's value is -1/18 for the first "
      "player.";
  r.chart = {"Kuhn poker: exploitability", "iteration", "log10 exploitability", {}, 0, 0, 720, 420};
  const TreeSolution c = cfr(tree, kIterations, 500);
  const TreeSolution simultaneous = cfr(tree, kIterations, 500, false);
  const TreeSolution x = extensive_fictitious_play(tree, kIterations, 500);
  const auto halve = [](std::vector<double> v) {
    for (double& e : v) e /= 2;
    return v;
  };
  r.chart.series.push_back(
      {"CFR", as_doubles(c.curve.iterations), log10_of(halve(c.curve.nash_conv)), {}, {}, false});
  r.chart.series.push_back({"CFR, simultaneous updates",
                            as_doubles(simultaneous.curve.iterations),
                            log10_of(halve(simultaneous.curve.nash_conv)),
                            {},
                            {},
                            false});
  r.chart.series.push_back(
      {"XFP", as_doubles(x.curve.iterations), log10_of(halve(x.curve.nash_conv)), {}, {}, false});
  r.checks = {
      {"CFR value after 300 iterations (within 1e-3 of -1/18)",
       tree.value(cfr(tree, 300, 300).average), -1.0 / 18 - 1e-3, -1.0 / 18 + 1e-3},
      {"CFR exploitability", tree.exploitability(c.average), 0, 1e-4},
      {"CFR value for player 0 (-1/18 = -0.0556)", tree.value(c.average), -1.0 / 18 - 1e-3,
       -1.0 / 18 + 1e-3},
      {"XFP exploitability", tree.exploitability(x.average), 0, 1e-3},
      {"XFP value for player 0", tree.value(x.average), -1.0 / 18 - 2e-3, -1.0 / 18 + 2e-3}};
  curves_to_csv(r, "iteration");
  return r;
}

ExperimentReport coop_corridor(const ExperimentConfig& config) {
  const int runs = runs_or(config, 20);
  CorridorSwap task(50);
  CorridorSwapJoint joint(task);
  const double optimum =
      value_iteration(joint, 1.0).v[static_cast<std::size_t>(task.start_state())];
  ControlConfig cc;
  cc.alpha = 0.5;
  cc.epsilon = 0.1;
  cc.gamma = 1.0;
  cc.episodes = 400;
  cc.max_steps = task.max_steps();
  ExperimentReport r;
  r.summary =
      "Two agents swap the ends of a corridor with one bay (one must step aside): independent\n"
      "Q-learners, each on its own table (Tan 1993; Claus & Boutilier 1998), against a "
      "joint-action learner (Q-learning on the joint actions), " +
      std::to_string(runs) + " seeds of " + std::to_string(cc.episodes) +
      " episodes, alpha 0.5, epsilon 0.1.\nTruth: the optimum by value iteration on the joint "
      "MDP (" +
      std::to_string(static_cast<int>(-optimum)) + " steps).";
  r.chart = {"Corridor swap: online return per episode", "episode", "return", {}, 0, 0, 720, 420};
  std::vector<double> jal_curve(static_cast<std::size_t>(cc.episodes), 0.0), iql_curve = jal_curve;
  int jal_optimal = 0, iql_optimal = 0;
  double jal_mean = 0, iql_mean = 0;
  constexpr int kA = CorridorSwap::kMoves;
  for (int run = 0; run < runs; ++run) {
    Rng rng(config.seed * 1000 + static_cast<std::uint64_t>(run));
    const ControlResult jal = td_control(joint, TdControl::kQLearning, cc, rng);
    const IndependentQResult iql = independent_q_learning(task, cc, rng);
    for (int e = 0; e < cc.episodes; ++e) {
      jal_curve[static_cast<std::size_t>(e)] += jal.returns[static_cast<std::size_t>(e)] / runs;
      iql_curve[static_cast<std::size_t>(e)] += iql.returns[static_cast<std::size_t>(e)] / runs;
    }
    const double jal_greedy = play_episode(task, [&](int agent, std::int64_t obs) {
      const int ja = greedy(jal.q, static_cast<int>(obs), kA * kA);
      return static_cast<std::int64_t>(agent == 0 ? ja / kA : ja % kA);
    });
    const double iql_greedy = play_episode(task, [&](int agent, std::int64_t obs) {
      return static_cast<std::int64_t>(
          greedy(iql.q[static_cast<std::size_t>(agent)], static_cast<int>(obs), kA));
    });
    jal_optimal += jal_greedy == optimum;
    iql_optimal += iql_greedy == optimum;
    jal_mean += jal_greedy / runs;
    iql_mean += iql_greedy / runs;
  }
  r.chart.series.push_back(
      {"joint-action learner", steps_axis(jal_curve.size()), jal_curve, {}, {}, false});
  r.chart.series.push_back(
      {"independent learners", steps_axis(iql_curve.size()), iql_curve, {}, {}, false});
  r.chart.series.push_back(
      {"optimum", {1.0, static_cast<double>(cc.episodes)}, {optimum, optimum}, {}, {}, false});
  r.checks = {
      {"optimal return (value iteration; 6 steps by hand)", optimum, -6, -6},
      {"joint-action learner: share of seeds greedy at the optimum",
       static_cast<double>(jal_optimal) / runs, 0.9, 1.0},
      {"independent learners: share of seeds greedy at the optimum (reported)",
       static_cast<double>(iql_optimal) / runs, -1e9, 1e9},
      {"joint-action learner: greedy return, mean (reported)", jal_mean, -1e9, 1e9},
      {"independent learners: greedy return, mean (reported)", iql_mean, -1e9, 1e9},
      {"episodes 301-400 online return, joint (reported)", mean_of(jal_curve, 300, 400), -1e9, 1e9},
      {"episodes 301-400 online return, independent (reported)", mean_of(iql_curve, 300, 400), -1e9,
       1e9}};
  curves_to_csv(r, "episode");
  return r;
}

}  // namespace

std::vector<Experiment> multi_agent_experiments() {
  return {
      {"matrix-games",
       "Fictitious play and regret-matching self-play on matrix games, exact NashConv",
       matrix_games},
      {"kuhn-poker", "CFR and extensive-form fictitious play on Kuhn poker, exact exploitability",
       kuhn_poker},
      {"coop-corridor",
       "Independent Q-learners against a joint-action learner on a two-agent corridor swap",
       coop_corridor}};
}

}  // namespace arbor::rl
