// `arbor report --db run.sqlite`: what a training run did, as a Markdown
// page with SVG charts beside it: the loss per training step, the gating
// record, and the strength of each generation measured by matches against
// the first generation and against pure UCT with rollouts.
#pragma once

#include <cstdint>
#include <string>

#include "cli/command.h"
#include "cli/search_options.h"

namespace arbor::cli {

struct ReportConfig {
  std::string db;
  std::string out;  // the report's folder; empty: "<db stem>-report" beside the db
  int games = 20;   // per pairing, colours alternating
  int visits = 50;  // the nets' visits per move
  int uct_playouts = 1000;
  int max_generations = 12;  // evenly spread over the run, always with the first and the last
  std::int64_t seed = 1;
  // The nets' search (its root noise aside), as in self-play and gating.
  SearchOptions search = selfplay_search_options();
};

// Writes the report; returns the path of its Markdown page. Throws
// selfplay::StoreError or nn::NnError on a store or model problem.
std::string write_report(const ReportConfig& config);

Command add_report_command(CLI::App& parent);

}  // namespace arbor::cli
