// `arbor rl list` and `arbor rl run NAME`: the reinforcement-learning
// chapters' experiments, each against its published result; a table on
// stdout, the curves as CSV and an SVG chart in the output folder.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>

#include "cli/command.h"
#include "cli/options.h"
#include "cli/rl_board_experiments.h"
#include "rl/experiments.h"

namespace arbor::cli {
namespace {

struct RlRunConfig {
  std::string name;
  std::int64_t seed = 1;
  int runs = 0;
  int threads = 2;
  bool client_processes = false;
  std::string out = "rl-results";
};

void write_csv(const std::string& path, const std::vector<std::string>& header,
               const std::vector<std::vector<double>>& rows) {
  std::ofstream csv(path);
  for (std::size_t i = 0; i < header.size(); ++i) csv << (i ? "," : "") << header[i];
  csv << "\n";
  for (const auto& row : rows) {
    for (std::size_t i = 0; i < row.size(); ++i) csv << (i ? "," : "") << row[i];
    csv << "\n";
  }
  if (!csv) throw ConfigError("cannot write " + path);
}

// rl/'s experiments, then those on the board games.
const std::vector<rl::Experiment>& all_experiments() {
  static const std::vector<rl::Experiment> all = [] {
    std::vector<rl::Experiment> v = rl::experiments();
    for (rl::Experiment& e : board_game_experiments()) v.push_back(std::move(e));
    return v;
  }();
  return all;
}

int run_rl(const RlRunConfig& cfg) {
  const rl::Experiment* e = nullptr;
  for (const rl::Experiment& x : all_experiments())
    if (x.name == cfg.name) e = &x;
  if (!e) throw ConfigError("no experiment '" + cfg.name + "' (see `arbor rl list`)");
  rl::ExperimentConfig ec;
  ec.seed = static_cast<std::uint64_t>(cfg.seed);
  ec.runs = cfg.runs;
  ec.threads = cfg.threads;
  ec.client_processes = cfg.client_processes;
  if (isatty(STDERR_FILENO)) {
    ec.progress = [](double done) {
      const int width = 30, filled = static_cast<int>(done * width + 0.5);
      std::fprintf(stderr, "\r[%s%s] %3.0f%%",
                   std::string(static_cast<std::size_t>(filled), '#').c_str(),
                   std::string(static_cast<std::size_t>(width - filled), ' ').c_str(), 100 * done);
      std::fflush(stderr);
    };
  }
  const auto t0 = std::chrono::steady_clock::now();
  const rl::ExperimentReport r = e->run(ec);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (ec.progress) std::fprintf(stderr, "\n");
  std::printf("%s: %s\n%s\n\n", e->name.c_str(), e->description.c_str(), r.summary.c_str());
  std::printf("%-58s %10s  %-20s %s\n", "figure", "measured", "published band", "");
  int outside = 0;
  for (const rl::Check& c : r.checks) {
    const bool reported = c.low < -1e8;
    char band[64] = "";
    if (!reported) std::snprintf(band, sizeof band, "[%g, %g]", c.low, c.high);
    std::printf("%-58s %10.4f  %-20s %s\n", c.what.c_str(), c.value, band,
                reported     ? ""
                : c.passed() ? "ok"
                             : "OUTSIDE");
    outside += !reported && !c.passed();
  }
  std::filesystem::create_directories(cfg.out);
  const std::string base = (std::filesystem::path(cfg.out) / e->name).string();
  write_csv(base + ".csv", r.csv_header, r.csv_rows);
  if (!r.episode_rows.empty()) write_csv(base + "-episodes.csv", r.episodes_header, r.episode_rows);
  write_svg(base + ".svg", r.chart);
  std::printf("\n%s; %.1f s; wrote %s.csv%s and %s.svg\n",
              outside ? (std::to_string(outside) + " figure(s) OUTSIDE the published band").c_str()
                      : "every figure within its published band",
              seconds, base.c_str(),
              r.episode_rows.empty() ? "" : (", " + base + "-episodes.csv").c_str(), base.c_str());
  return outside ? 1 : 0;
}

}  // namespace

Command add_rl_command(CLI::App& parent) {
  CLI::App* app =
      add_subcommand(parent, "rl", "Reinforcement-learning experiments against published results");
  require_subcommands(*app, 1, 1);
  CLI::App* list = add_subcommand(*app, "list", "The experiments");
  CLI::App* run = add_subcommand(*app, "run", "Run one experiment: table, CSV and SVG chart");
  auto cfg = std::make_shared<RlRunConfig>();
  add_positional(*run, "experiment", &cfg->name, "Experiment name (see list)");
  auto options = std::make_shared<Options>(*run);
  options->add("seed", &cfg->seed, "Seed (run r uses seed + r)", 0,
               std::numeric_limits<std::int64_t>::max());
  options->add("runs", &cfg->runs, "Independent runs averaged (0: the published number)", 0,
               1'000'000);
  options->add("threads", &cfg->threads, "Worker threads of the agents that have them (A3C)", 1,
               256);
  options->add("client-processes", &cfg->client_processes,
               "Federated experiments: each client in its own process (default: threads)");
  options->add("out", &cfg->out, "Folder for the CSV and the chart");
  return {app, [=] {
            if (was_given(*list)) {
              for (const rl::Experiment& e : all_experiments())
                std::printf("%-22s %s\n", e.name.c_str(), e.description.c_str());
              return 0;
            }
            options->resolve();
            if (options->print_config_if_requested()) return 0;
            return run_rl(*cfg);
          }};
}

}  // namespace arbor::cli
