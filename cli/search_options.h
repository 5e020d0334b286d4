// The knobs of one search (engine/search_config.h) as flags and TOML keys,
// spelled the same in every subcommand that searches: play, duel, gtp and
// gomocup bind all of them through their engine options; selfplay and loop
// bind the PUCT ones for their self-play games.
#pragma once

#include <cstdint>
#include <string>

#include "cli/options.h"
#include "engine/search_config.h"

namespace arbor::cli {

// Plain values in the units a user types; search_config_of() turns them
// into a SearchConfig. Defaults are SearchConfig's, except the cap, which
// is per tree.
struct SearchOptions {
  double c_uct = 1.4142135623730951;
  double c_puct = 1.5;
  std::string fpu = "parent-minus";  // first-play urgency: parent-minus | loss
  double fpu_reduction = 0.25;
  int expand_visits = 1;
  double dirichlet_epsilon = 0.0;
  double dirichlet_alpha = 0.0;  // 0: 10 / legal moves
  std::string root = "tree";     // the root's rule: tree | gumbel
  int gumbel_actions = 16;
  bool gumbel_noise = false;
  int threads = 1;
  std::int64_t max_memory_mb = 1024;
  std::int64_t seed = 1;
};

// Which knobs a subcommand binds.
enum SearchKnobs : unsigned {
  kKnobsPuct = 1,      // c-puct, fpu, fpu-reduction
  kKnobsUct = 2,       // c-uct
  kKnobsExpand = 4,    // expand-visits
  kKnobsNoise = 8,     // dirichlet-epsilon, dirichlet-alpha
  kKnobsThreads = 16,  // threads (search threads on one tree)
  kKnobsMemory = 32,   // max-memory-mb
  kKnobsSeed = 64,
  kKnobsRoot = 128,  // root, gumbel-actions, gumbel-noise
  kKnobsAll = 255,
};

// Registers --{prefix}c-puct, --{prefix}fpu, ... for the knobs named.
void add_search_options(Options& options, SearchOptions& s, const std::string& prefix,
                        unsigned knobs = kKnobsAll);

// The SearchConfig for `rule` (its seed included), and back.
SearchConfig search_config_of(const SearchOptions& s, SelectionRule rule);
SearchOptions search_options_of(const SearchConfig& c);

// Self-play's knobs at their defaults (selfplay::default_selfplay_search).
SearchOptions selfplay_search_options();

// How nets meet in gating and reports: the PUCT search of `s` without its
// root noise, one thread.
SearchConfig noiseless_search_of(const SearchOptions& s);

}  // namespace arbor::cli
