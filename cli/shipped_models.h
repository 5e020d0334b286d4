// The nets shipped in models/, found in $ARBOR_MODELS_DIR or else in the
// source tree's models/ (where a built tree finds them), so that an engine
// named without its weight files plays the shipped ones.
#pragma once

#include <string>

#include "cli/players.h"

namespace arbor::cli {

// The path of `file` among the shipped nets; empty when it is not there.
std::string shipped_model(const std::string& file);

// For 9x9 Go: the shipped nets that `e`'s engine needs and was not given
// (zero: go9-zero.arbnn; alphago: the SL policy, the value net and the
// rollout policy). Other engines and boards are left as they are.
void use_shipped_go9_nets(EngineSettings& e);

}  // namespace arbor::cli
