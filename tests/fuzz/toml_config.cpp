// Config files (--config FILE): TOML text into the options every searching
// subcommand binds (engine, nets, limits, the search knobs). Beyond "no
// crash": a bad file is a ConfigError, never another failure; a flag given
// on the command line beats the file; and a configuration that resolves
// prints (--print-config) to a text that resolves to the same
// configuration.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>

#include "cli/engine_options.h"
#include "cli/options.h"
#include "tests/fuzz/check.h"

namespace {

using namespace arbor::cli;

// One subcommand's bindings, the flag --seconds 2.5 given; the resolved
// configuration printed as TOML, or nullopt when `text` is refused.
std::optional<std::string> resolved(const std::string& text) {
  CLI::App app;
  Options options(app);
  EngineSettings e;
  add_engine_options(options, e, "");
  app.parse("--seconds 2.5", false);
  try {
    options.resolve_text(text, "fuzz.toml");
  } catch (const ConfigError&) {
    return std::nullopt;
  }
  arbor::fuzz::require(e.seconds == 2.5,
                       "the config file overrode a flag given on the command line");
  return options.to_toml();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::optional<std::string> printed = resolved(text);
  if (!printed) return 0;
  const std::optional<std::string> again = resolved(*printed);
  arbor::fuzz::require(again.has_value(),
                       "a resolved configuration printed to a refused file:\n" + *printed);
  arbor::fuzz::require(*again == *printed,
                       "a printed configuration resolved to another:\n" + *printed + "\n" + *again);
  return 0;
}
