// The published results the rl/ module reproduces, as named experiments:
// each runs the algorithms with the book's settings, compares its figures
// with the published band, and returns a table, a CSV of the curves and a
// chart. `arbor rl run NAME` prints and writes them; the tests run the same
// code with fewer runs.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/svg_chart.h"

namespace arbor::rl {

struct ExperimentConfig {
  std::uint64_t seed = 1;
  int runs = 0;     // 0: the published number of runs
  int threads = 2;  // for the agents with worker threads (A3C)
  // Federated experiments: each client in its own process instead of a
  // thread (the same figures; the seeds then run one after another).
  bool client_processes = false;
  // Called now and then with the share done (a progress bar on a terminal).
  std::function<void(double)> progress;
};

// A figure and the band the published result puts it in.
struct Check {
  std::string what;
  double value = 0, low = 0, high = 0;
  bool passed() const { return value >= low && value <= high; }
};

struct ExperimentReport {
  std::string summary;  // a few lines: settings and the source
  std::vector<Check> checks;
  Chart chart;
  std::vector<std::string> csv_header;
  std::vector<std::vector<double>> csv_rows;
  // Per-episode statistics of the training runs, where the agents log them
  // (written as NAME-episodes.csv).
  std::vector<std::string> episodes_header;
  std::vector<std::vector<double>> episode_rows;
};

struct Experiment {
  std::string name, description;
  std::function<ExperimentReport(const ExperimentConfig&)> run;
};

const std::vector<Experiment>& experiments();
const Experiment* find_experiment(const std::string& name);

}  // namespace arbor::rl
