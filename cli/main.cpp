// arbor: the one binary. Dispatches to subcommands; each lives in its own file.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <vector>

#include "arbor_version.h"
#include "cli/command.h"
#include "cli/engine_options.h"
#include "cli/game_choice.h"
#include "cli/options.h"
#include "cli/report.h"

namespace {

// The deepest subcommand the user named, for printing the right usage.
const CLI::App* selected_app(const CLI::App& app) {
  const CLI::App* current = &app;
  while (true) {
    const auto subs = current->get_subcommands();
    if (subs.empty()) return current;
    current = subs.front();
  }
}

std::string one_line(std::string s) {
  for (char& c : s)
    if (c == '\n') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  // Gomocup managers run brains by file name: as pbrain-arbor this binary
  // is `arbor gomocup`.
  std::vector<char*> args(argv, argv + argc);
  const std::string self = std::filesystem::path(argv[0]).filename().string();
  std::string gomocup = "gomocup";
  if (self.rfind("pbrain-", 0) == 0) args.insert(args.begin() + 1, gomocup.data());
  argc = static_cast<int>(args.size());
  argv = args.data();
  CLI::App app{"Arbor: Monte Carlo tree search engine for Go, gomoku and Stratego-lite", "arbor"};
  app.require_subcommand(1);

  CLI::App* version = app.add_subcommand("version", "Print the version and the git revision");
  std::vector<arbor::cli::Command> commands;
  commands.push_back(arbor::cli::add_play_command(app));
  commands.push_back(arbor::cli::add_bench_command(app));
  commands.push_back(arbor::cli::add_duel_command(app));
  commands.push_back(arbor::cli::add_gtp_command(app));
  commands.push_back(arbor::cli::add_gomocup_command(app));
  commands.push_back(arbor::cli::add_match_command(app));
  commands.push_back(arbor::cli::add_nn_command(app));
  commands.push_back(arbor::cli::add_selfplay_command(app));
  commands.push_back(arbor::cli::add_train_command(app));
  commands.push_back(arbor::cli::add_gate_command(app));
  commands.push_back(arbor::cli::add_loop_command(app));
  commands.push_back(arbor::cli::add_belief_train_command(app));
  commands.push_back(arbor::cli::add_report_command(app));
  commands.push_back(arbor::cli::add_store_command(app));
  commands.push_back(arbor::cli::add_expert_games_command(app));
  commands.push_back(arbor::cli::add_import_sgf_command(app));
  commands.push_back(arbor::cli::add_sl_train_command(app));
  commands.push_back(arbor::cli::add_rollout_train_command(app));
  commands.push_back(arbor::cli::add_rl_policy_command(app));
  commands.push_back(arbor::cli::add_value_games_command(app));
  commands.push_back(arbor::cli::add_value_train_command(app));
  commands.push_back(arbor::cli::add_rl_command(app));
  // Set after the subcommands, which would otherwise inherit it.
  {
    std::string games;
    for (const std::string& name : arbor::cli::game_names(arbor::cli::AllGames{}))
      games += (games.empty() ? "" : ", ") + name;
    app.footer("\nGames: " + games + "\nEngines (--engine):\n" + arbor::cli::engine_listing());
  }

  // CLI11 would report a misspelt command as "a subcommand is required".
  if (argc > 1 && argv[1][0] != '-') {
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands({})) known = known || sub->check_name(argv[1]);
    if (!known) {
      std::cerr << "arbor: error: unknown command '" << argv[1] << "'\n\n" << app.help();
      return 2;
    }
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);  // --help
  } catch (const CLI::ParseError& e) {
    const CLI::App* where = selected_app(app);
    std::cerr << "arbor: error: " << one_line(e.what()) << "\n\n"
              << where->help(where == &app ? "" : "arbor");
    return 2;
  }

  if (version->parsed()) {
    std::printf("arbor %s (git %s)\n", ARBOR_VERSION, ARBOR_GIT_REVISION);
    return 0;
  }
  for (auto& command : commands) {
    if (!command.app->parsed()) continue;
    try {
      return command.run();
    } catch (const arbor::cli::ConfigError& e) {
      std::cerr << "arbor " << command.app->get_name() << ": error: " << e.what() << "\n";
      return 2;
    }
  }
  return 2;
}
