// `arbor store`: a run's store as a whole.
//   arbor store copy --from run.sqlite --to postgresql://arbor@server/go9
#include <cstdio>

#include "cli/command.h"
#include "cli/options.h"
#include "selfplay/store.h"
#include "selfplay/store_copy.h"

namespace arbor::cli {
namespace {

struct CopyConfig {
  std::string from, to;
};

int run_copy(const CopyConfig& c) {
  if (c.from.empty()) throw ConfigError("from: the store to copy is required");
  if (c.to.empty()) throw ConfigError("to: the store to copy into is required");
  auto from = selfplay::open_store(c.from, false);
  auto to = selfplay::open_store(c.to, true);
  const selfplay::CopyReport r =
      selfplay::copy_store(*from, *to, [](const selfplay::CopyReport& p) {
        std::fprintf(stderr, "\rstore copy: %lld games, %lld samples ",
                     static_cast<long long>(p.games), static_cast<long long>(p.samples));
      });
  std::fprintf(stderr, "\n");
  for (const std::string& m : r.missing_nets)
    std::fprintf(stderr,
                 "arbor store copy: warning: %s: no net in the store nor a file that matches its "
                 "SHA-256; its row is copied without it\n",
                 m.c_str());
  std::printf(
      "store copy: %lld games, %lld samples, %lld models (%lld with their nets), %lld "
      "gates from %s to %s\n",
      static_cast<long long>(r.games), static_cast<long long>(r.samples),
      static_cast<long long>(r.models), static_cast<long long>(r.nets),
      static_cast<long long>(r.gates), c.from.c_str(), c.to.c_str());
  return 0;
}

}  // namespace

Command add_store_command(CLI::App& parent) {
  CLI::App* app = add_subcommand(parent, "store", "A run's store as a whole");
  require_subcommands(*app, 1, 1);
  CLI::App* copy = add_subcommand(
      *app, "copy", "Copy a run into an empty store (SQLite file or postgresql:// URI)");
  auto cfg = std::make_shared<CopyConfig>();
  auto opts = std::make_shared<Options>(*copy);
  opts->add("from", &cfg->from, "The run's store");
  opts->add("to", &cfg->to, "An empty store: a new SQLite file, or a server's empty database");
  return {app, [=] {
            opts->resolve();
            if (opts->print_config_if_requested()) return 0;
            try {
              return run_copy(*cfg);
            } catch (const selfplay::StoreError& e) {
              std::fprintf(stderr, "arbor store copy: error: %s\n", e.what());
              return 1;
            }
          }};
}

}  // namespace arbor::cli
