// Sequential probability ratio test for "is engine a at least elo1 better
// than b, or at most elo0?", from win/draw/loss counts: the generalized SPRT
// with the normal approximation of the score (as engine testing frameworks
// use), alpha = beta = 0.05 unless given.
#pragma once

#include <cmath>

namespace arbor::cli {

inline double expected_score(double elo) { return 1.0 / (1.0 + std::pow(10.0, -elo / 400.0)); }

// Log-likelihood ratio of H1 (elo1) against H0 (elo0); 0 while the games
// carry no variance yet.
inline double sprt_llr(int wins, int draws, int losses, double elo0, double elo1) {
  if (wins + draws + losses == 0) return 0.0;
  double w = wins, d = draws, l = losses;
  // A one-sided record has no variance under the normal approximation; half
  // a game each way keeps the ratio defined.
  if (wins + draws == 0 || losses + draws == 0) w += 0.5, l += 0.5;
  const double n = w + d + l;
  const double s = (w + 0.5 * d) / n;
  const double var = (w * (1 - s) * (1 - s) + d * (0.5 - s) * (0.5 - s) + l * s * s) / n;
  if (var <= 0) return 0.0;
  const double s0 = expected_score(elo0), s1 = expected_score(elo1);
  return n * (s1 - s0) * (2 * s - s0 - s1) / (2 * var);
}

struct SprtBounds {
  double lower, upper;
};
inline SprtBounds sprt_bounds(double alpha = 0.05, double beta = 0.05) {
  return {std::log(beta / (1 - alpha)), std::log((1 - beta) / alpha)};
}

}  // namespace arbor::cli
