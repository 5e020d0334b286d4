#include "cli/options.h"

#include <toml++/toml.h>
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

namespace arbor::cli {

Options::Options(CLI::App& app) : app_(app) {
  app_.add_option("--config", config_path_, "TOML file with values for any of the options below")
      ->check(CLI::ExistingFile);
  app_.add_flag("--print-config", print_config_, "Print the resolved configuration and exit");
}

Options::Entry& Options::push(const std::string& key, Field field, CLI::Option* option) {
  Entry e;
  e.key = key;
  e.field = field;
  e.option = option;
  entries_.push_back(std::move(e));
  return entries_.back();
}

void Options::add(const std::string& key, int* field, const std::string& help, std::int64_t lo,
                  std::int64_t hi) {
  auto& e = push(key, field, app_.add_option("--" + key, *field, help)->capture_default_str());
  e.lo = static_cast<double>(lo), e.hi = static_cast<double>(hi), e.ranged = true;
}

void Options::add(const std::string& key, std::int64_t* field, const std::string& help,
                  std::int64_t lo, std::int64_t hi) {
  auto& e = push(key, field, app_.add_option("--" + key, *field, help)->capture_default_str());
  e.lo = static_cast<double>(lo), e.hi = static_cast<double>(hi), e.ranged = true;
}

void Options::add(const std::string& key, double* field, const std::string& help, double lo,
                  double hi) {
  auto& e = push(key, field, app_.add_option("--" + key, *field, help)->capture_default_str());
  e.lo = lo, e.hi = hi, e.ranged = true;
}

void Options::add(const std::string& key, bool* field, const std::string& help) {
  push(key, field, app_.add_flag("--" + key + ",!--no-" + key, *field, help));
}

void Options::add(const std::string& key, std::string* field, const std::string& help,
                  std::vector<std::string> choices) {
  std::string text = help;
  if (!choices.empty()) {
    text += " (";
    for (std::size_t i = 0; i < choices.size(); ++i) text += (i ? "|" : "") + choices[i];
    text += ")";
  }
  auto& e = push(key, field, app_.add_option("--" + key, *field, text)->capture_default_str());
  e.choices = std::move(choices);
}

namespace {

template <class T>
T integer_value(const toml::node& node, const std::string& key, const std::string& path) {
  const auto* v = node.as_integer();
  if (v == nullptr) throw ConfigError(path + ": key '" + key + "' must be an integer");
  const std::int64_t x = v->get();
  if (x < std::numeric_limits<T>::min() || x > std::numeric_limits<T>::max())
    throw ConfigError(path + ": key '" + key + "' is out of range");
  return static_cast<T>(x);
}

ConfigError parse_error_of(const toml::parse_error& err, const std::string& path) {
  std::ostringstream os;
  os << path << ":" << err.source().begin.line << ":" << err.source().begin.column << ": "
     << err.description();
  return ConfigError(os.str());
}

}  // namespace

template <class Table>
void Options::load_table(const Table& table, const std::string& path) {
  std::set<std::string> known;
  for (Entry& e : entries_) {
    known.insert(e.key);
    const toml::node* node = table.get(e.key);
    if (node == nullptr || e.option->count() > 0) continue;  // a flag beats the file
    e.from_file = true;
    std::visit(
        [&](auto* field) {
          using T = std::remove_pointer_t<decltype(field)>;
          if constexpr (std::is_same_v<T, bool>) {
            const auto* v = node->as_boolean();
            if (v == nullptr)
              throw ConfigError(path + ": key '" + e.key + "' must be true or false");
            *field = v->get();
          } else if constexpr (std::is_same_v<T, std::string>) {
            const auto* v = node->as_string();
            if (v == nullptr) throw ConfigError(path + ": key '" + e.key + "' must be a string");
            *field = v->get();
          } else if constexpr (std::is_same_v<T, double>) {
            if (const auto* i = node->as_integer()) {
              *field = static_cast<double>(i->get());
            } else if (const auto* f = node->as_floating_point()) {
              *field = f->get();
            } else {
              throw ConfigError(path + ": key '" + e.key + "' must be a number");
            }
          } else {
            *field = integer_value<T>(*node, e.key, path);
          }
        },
        e.field);
  }
  for (const auto& [k, v] : table) {
    const std::string key(k.str());
    if (!known.contains(key)) throw ConfigError(path + ": unknown key '" + key + "'");
  }
}

void Options::load_file(const std::string& path) {
  try {
    load_table(toml::parse_file(path), path);
  } catch (const toml::parse_error& err) {
    throw parse_error_of(err, path);
  }
}

void Options::check(const Entry& e) const {
  std::visit(
      [&](auto* field) {
        using T = std::remove_pointer_t<decltype(field)>;
        if constexpr (std::is_same_v<T, std::string>) {
          if (e.choices.empty()) return;
          for (const auto& c : e.choices)
            if (*field == c) return;
          std::string list;
          for (std::size_t i = 0; i < e.choices.size(); ++i) list += (i ? ", " : "") + e.choices[i];
          throw ConfigError(e.key + ": '" + *field + "' is not one of " + list);
        } else if constexpr (!std::is_same_v<T, bool>) {
          if (!e.ranged) return;
          const double x = static_cast<double>(*field);
          if (!(x >= e.lo && x <= e.hi) || std::isnan(x)) {
            std::ostringstream os;
            os << e.key << ": " << *field << " is out of range [" << e.lo << ", " << e.hi << "]";
            throw ConfigError(os.str());
          }
        }
      },
      e.field);
}

bool Options::given(const std::string& key) const {
  for (const Entry& e : entries_)
    if (e.key == key) return e.from_file || e.option->count() > 0;
  return false;
}

void Options::resolve() {
  if (!config_path_.empty()) load_file(config_path_);
  for (const Entry& e : entries_) check(e);
}

void Options::resolve_text(const std::string& toml_text, const std::string& source) {
  try {
    load_table(toml::parse(toml_text, source), source);
  } catch (const toml::parse_error& err) {
    throw parse_error_of(err, source);
  }
  for (const Entry& e : entries_) check(e);
}

bool Options::print_config_if_requested() const {
  if (!print_config_) return false;
  std::fputs(to_toml().c_str(), stdout);
  std::fflush(stdout);
  return true;
}

std::string Options::to_toml() const {
  toml::table table;
  for (const Entry& e : entries_) {
    std::visit(
        [&](auto* field) {
          using T = std::remove_pointer_t<decltype(field)>;
          if constexpr (std::is_same_v<T, int>) {
            table.insert(e.key, static_cast<std::int64_t>(*field));
          } else {
            table.insert(e.key, *field);
          }
        },
        e.field);
  }
  std::ostringstream os;
  os << table << "\n";
  return os.str();
}

CLI::App* add_subcommand(CLI::App& parent, const std::string& name, const std::string& help) {
  return parent.add_subcommand(name, help);
}

void require_subcommands(CLI::App& app, int min, int max) {
  app.require_subcommand(static_cast<std::size_t>(min), static_cast<std::size_t>(max));
}

void add_positional(CLI::App& app, const std::string& name, std::string* field,
                    const std::string& help) {
  app.add_option(name, *field, help)->required();
}

bool was_given(const CLI::App& app) { return app.parsed(); }

std::string name_of(const CLI::App& app) { return app.get_name(); }

}  // namespace arbor::cli
