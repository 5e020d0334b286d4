// Win rates and Elo differences for match tables.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

namespace arbor::cli {

// Wilson score interval (95%) for a score of `points` in n games.
inline std::pair<double, double> wilson(double points, int n) {
  if (n == 0) return {0, 1};
  const double z = 1.96, p = points / n;
  const double centre = (p + z * z / (2 * n)) / (1 + z * z / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z * z / (4.0 * n * n)) / (1 + z * z / n);
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

// The Elo difference that predicts a score share p.
inline std::string elo_text(double p) {
  if (p <= 0) return "-inf";
  if (p >= 1) return "+inf";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%+.0f", -400.0 * std::log10(1.0 / p - 1.0));
  return buf;
}

}  // namespace arbor::cli
