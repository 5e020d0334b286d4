// SHA-256 (FIPS 180-4), for identifying model files in a run's store.
#pragma once

#include <string>
#include <string_view>

namespace arbor {

// Lower-case hex digest.
std::string sha256_hex(std::string_view data);

}  // namespace arbor
