// Binds the fields of a subcommand's config struct to command-line flags and
// to keys of an optional TOML config file, with one spelling for both
// (`--playouts 800` on the command line, `playouts = 800` in the file).
// Precedence: built-in default < config file < flag. Every value is range
// checked after both are read; unknown file keys are an error; the resolved
// configuration prints as TOML (`--print-config`).
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace CLI {
class App;
class Option;
}  // namespace CLI

namespace arbor::cli {

// A bad value or file: the message names the key and is shown to the user.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Options {
 public:
  explicit Options(CLI::App& app);
  Options(const Options&) = delete;
  Options& operator=(const Options&) = delete;

  void add(const std::string& key, int* field, const std::string& help, std::int64_t lo,
           std::int64_t hi);
  void add(const std::string& key, std::int64_t* field, const std::string& help, std::int64_t lo,
           std::int64_t hi);
  void add(const std::string& key, double* field, const std::string& help, double lo, double hi);
  void add(const std::string& key, bool* field, const std::string& help);
  void add(const std::string& key, std::string* field, const std::string& help,
           std::vector<std::string> choices = {});

  // Reads the config file if one was named, then checks every value.
  // Throws ConfigError. Call after the command line has been parsed.
  void resolve();
  // As resolve(), with a config file's text in place of the file (`source`
  // names it in messages): for tests and fuzzing.
  void resolve_text(const std::string& toml_text, const std::string& source);

  // With --print-config: prints the resolved configuration as TOML on
  // stdout and returns true (the command then stops).
  bool print_config_if_requested() const;
  // Whether the flag or the config file set `key` (after resolve()).
  bool given(const std::string& key) const;
  std::string to_toml() const;

 private:
  using Field = std::variant<int*, std::int64_t*, double*, bool*, std::string*>;
  struct Entry {
    std::string key;
    Field field;
    CLI::Option* option = nullptr;
    double lo = 0, hi = 0;
    bool ranged = false;
    std::vector<std::string> choices;
    bool from_file = false;
  };
  Entry& push(const std::string& key, Field field, CLI::Option* option);
  void load_file(const std::string& path);
  // A parsed TOML table (a template so that toml++'s header stays in options.cpp).
  template <class Table>
  void load_table(const Table& table, const std::string& path);
  void check(const Entry& e) const;

  CLI::App& app_;
  std::vector<Entry> entries_;
  std::string config_path_;
  bool print_config_ = false;
};

// The few CLI11 calls a subcommand makes besides its options. They live in
// options.cpp so that CLI11's header, which costs 7 to 12 s of compile time
// in every source that includes it, is compiled in two sources only
// (options.cpp and main.cpp).
CLI::App* add_subcommand(CLI::App& parent, const std::string& name, const std::string& help);
// Between `min` and `max` of the app's own subcommands must be given.
void require_subcommands(CLI::App& app, int min, int max);
// A required positional argument.
void add_positional(CLI::App& app, const std::string& name, std::string* field,
                    const std::string& help);
// Whether the command line chose this (sub)command.
bool was_given(const CLI::App& app);
std::string name_of(const CLI::App& app);

}  // namespace arbor::cli
