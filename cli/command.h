// A subcommand of `arbor`: its CLI11 sub-app and what runs when it is chosen.
#pragma once

#include <functional>
#include <memory>

namespace CLI {
class App;
}

namespace arbor::cli {

struct Command {
  CLI::App* app = nullptr;
  // Returns the process exit code. May throw ConfigError (exit 2).
  std::function<int()> run;
};

Command add_play_command(CLI::App& parent);
Command add_bench_command(CLI::App& parent);
Command add_duel_command(CLI::App& parent);
Command add_gtp_command(CLI::App& parent);
Command add_gomocup_command(CLI::App& parent);
Command add_rl_command(CLI::App& parent);
Command add_match_command(CLI::App& parent);
Command add_nn_command(CLI::App& parent);
Command add_selfplay_command(CLI::App& parent);
Command add_train_command(CLI::App& parent);
Command add_gate_command(CLI::App& parent);
Command add_loop_command(CLI::App& parent);
Command add_store_command(CLI::App& parent);
Command add_expert_games_command(CLI::App& parent);
Command add_import_sgf_command(CLI::App& parent);
Command add_sl_train_command(CLI::App& parent);
Command add_rollout_train_command(CLI::App& parent);
Command add_rl_policy_command(CLI::App& parent);
Command add_value_games_command(CLI::App& parent);
Command add_value_train_command(CLI::App& parent);
Command add_belief_train_command(CLI::App& parent);

}  // namespace arbor::cli
