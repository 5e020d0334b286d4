#include "cli/shipped_models.h"

#include <cstdlib>
#include <filesystem>

namespace arbor::cli {

std::string shipped_model(const std::string& file) {
  const char* env = std::getenv("ARBOR_MODELS_DIR");
  const std::filesystem::path path =
      std::filesystem::path(env != nullptr ? env : ARBOR_MODELS_DIR) / file;
  return std::filesystem::is_regular_file(path) ? path.string() : std::string();
}

void use_shipped_go9_nets(EngineSettings& e) {
  const auto fill = [](std::string& field, const char* file) {
    if (field.empty()) field = shipped_model(file);
  };
  if (e.engine == "zero") fill(e.model, "go9-zero.arbnn");
  if (e.engine == "alphago" && e.model.empty()) {
    // The three belong together: a policy given by hand keeps the rest as given.
    fill(e.model, "go9-alphago-sl-policy.arbnn");
    fill(e.value_model, "go9-alphago-value.arbnn");
    fill(e.rollout_model, "go9-alphago-rollout.arblin");
  }
}

}  // namespace arbor::cli
