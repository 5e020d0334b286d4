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

}  // namespace arbor::cli
