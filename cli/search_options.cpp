#include "cli/search_options.h"

#include <limits>

#include "selfplay/selfplay.h"

namespace arbor::cli {

void add_search_options(Options& options, SearchOptions& s, const std::string& prefix,
                        unsigned knobs) {
  if (knobs & kKnobsPuct) {
    options.add(prefix + "c-puct", &s.c_puct, "PUCT exploration constant (zero, alphago)", 0.0,
                100.0);
    options.add(prefix + "fpu", &s.fpu,
                "PUCT value of an unvisited move: the parent's minus --fpu-reduction, or a loss",
                {"parent-minus", "loss"});
    options.add(prefix + "fpu-reduction", &s.fpu_reduction,
                "PUCT first-play urgency below the parent's value (with --fpu parent-minus)", 0.0,
                2.0);
  }
  if (knobs & kKnobsUct)
    options.add(prefix + "c-uct", &s.c_uct,
                "UCB1 exploration constant (Stratego's pimc and ismcts: their own when not given)",
                0.0, 100.0);
  if (knobs & kKnobsExpand)
    options.add(prefix + "expand-visits", &s.expand_visits,
                "Visits a leaf gets before it is expanded (0: at its first visit, as zero and "
                "alphago at the board always do)",
                0, 1 << 20);
  if (knobs & kKnobsNoise) {
    options.add(prefix + "dirichlet-epsilon", &s.dirichlet_epsilon,
                "Share of Dirichlet noise in the root priors (0: none)", 0.0, 1.0);
    options.add(prefix + "dirichlet-alpha", &s.dirichlet_alpha,
                "Dirichlet concentration (0: 10 / legal moves)", 0.0, 100.0);
  }
  if (knobs & kKnobsRoot) {
    options.add(prefix + "root", &s.root,
                "The root's rule: as the tree's, or Gumbel AlphaZero's sequential halving (needs "
                "--playouts or --visits; under a time limit alone the root is the tree's)",
                {"tree", "gumbel"});
    options.add(prefix + "gumbel-actions", &s.gumbel_actions,
                "Actions the Gumbel root samples and halves (m)", 1, 4096);
    options.add(prefix + "gumbel-noise", &s.gumbel_noise,
                "Gumbel root: sample the m actions and the move by Gumbel noise (self-play's "
                "default; off: the m best by prior and the best move, as in play, gating and "
                "reports)");
  }
  if (knobs & kKnobsThreads) options.add(prefix + "threads", &s.threads, "Search threads", 1, 256);
  if (knobs & kKnobsMemory)
    options.add(prefix + "max-memory-mb", &s.max_memory_mb, "Cap on the search tree, MiB", 1,
                1 << 20);
  if (knobs & kKnobsSeed)
    options.add(prefix + "seed", &s.seed, "Seed of the engine's random choices", 0,
                std::numeric_limits<std::int64_t>::max());
}

SearchConfig search_config_of(const SearchOptions& s, SelectionRule rule) {
  SearchConfig c;
  c.rule = rule;
  c.c_uct = static_cast<float>(s.c_uct);
  c.c_puct = static_cast<float>(s.c_puct);
  c.first_play = s.fpu == "loss" ? FirstPlay::kLoss : FirstPlay::kParentMinus;
  c.fpu_reduction = static_cast<float>(s.fpu_reduction);
  c.expand_visits = s.expand_visits;
  c.dirichlet_epsilon = static_cast<float>(s.dirichlet_epsilon);
  c.dirichlet_alpha = static_cast<float>(s.dirichlet_alpha);
  c.root_rule = s.root == "gumbel" ? RootRule::kGumbel : RootRule::kTree;
  c.gumbel_actions = s.gumbel_actions;
  c.gumbel_noise = s.gumbel_noise;
  c.threads = s.threads;
  c.max_memory = static_cast<std::size_t>(s.max_memory_mb) << 20;
  c.seed = static_cast<std::uint64_t>(s.seed);
  return c;
}

SearchOptions search_options_of(const SearchConfig& c) {
  SearchOptions s;
  s.c_uct = c.c_uct;
  s.c_puct = c.c_puct;
  s.fpu = c.first_play == FirstPlay::kLoss ? "loss" : "parent-minus";
  s.fpu_reduction = c.fpu_reduction;
  s.expand_visits = c.expand_visits;
  s.dirichlet_epsilon = c.dirichlet_epsilon;
  s.dirichlet_alpha = c.dirichlet_alpha;
  s.root = c.root_rule == RootRule::kGumbel ? "gumbel" : "tree";
  s.gumbel_actions = c.gumbel_actions;
  s.gumbel_noise = c.gumbel_noise;
  s.threads = c.threads;
  s.max_memory_mb = static_cast<std::int64_t>(c.max_memory >> 20);
  s.seed = static_cast<std::int64_t>(c.seed);
  return s;
}

SearchOptions selfplay_search_options() {
  return search_options_of(selfplay::default_selfplay_search());
}

SearchConfig noiseless_search_of(const SearchOptions& s) {
  SearchConfig c = search_config_of(s, SelectionRule::kPuct);
  c.dirichlet_epsilon = 0.0f;
  c.gumbel_noise = false;
  c.threads = 1;
  return c;
}

}  // namespace arbor::cli
