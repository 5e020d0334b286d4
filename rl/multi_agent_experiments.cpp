// The multi-agent chapter's results, with exact measures: self-play finding
// the equilibria of matrix games and of Kuhn poker, NashConv computed by a
// best response over the whole game (no sampling), and Kuhn's value of
// -1/18 for the first player.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "rl/agents/equilibrium.h"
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

}  // namespace

std::vector<Experiment> multi_agent_experiments() {
  return {
      {"matrix-games",
       "Fictitious play and regret-matching self-play on matrix games, exact NashConv",
       matrix_games},
      {"kuhn-poker", "CFR and extensive-form fictitious play on Kuhn poker, exact exploitability",
       kuhn_poker}};
}

}  // namespace arbor::rl
