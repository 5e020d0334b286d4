// The one exception every store backend throws.
#pragma once

#include <stdexcept>

namespace arbor::selfplay {

// Every store failure, with a message for the user (the file or server,
// the operation, the database's own words).
class StoreError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace arbor::selfplay
