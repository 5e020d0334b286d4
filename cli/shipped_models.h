// The nets shipped in models/, found in $ARBOR_MODELS_DIR or else in the
// source tree's models/ (where a built tree finds them), so that an engine
// named without its weight files plays the shipped ones.
#pragma once

#include <string>

namespace arbor::cli {

// The path of `file` among the shipped nets; empty when it is not there.
std::string shipped_model(const std::string& file);

}  // namespace arbor::cli
