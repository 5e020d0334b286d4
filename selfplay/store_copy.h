// A run moved between stores (a SQLite file to a server, or back): the
// run's identity, every model with its training log and its net, every
// game with its samples in id order (so the window and the held-out games
// are the same on the copy), and the gates.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "selfplay/store.h"

namespace arbor::selfplay {

struct CopyReport {
  std::int64_t games = 0, samples = 0, models = 0, nets = 0, gates = 0;
  // Generations whose net neither the store nor the recorded file holds:
  // their rows are copied, but a worker elsewhere cannot play them.
  std::vector<std::string> missing_nets;
};

// Copies `from` into `to`, which must hold no run, game or model yet
// (StoreError otherwise: a copy never mixes two runs). A net the source
// keeps goes with its model; else the recorded file, if it is the one the
// SHA-256 names. `progress` hears after every batch of games.
CopyReport copy_store(Store& from, Store& to,
                      const std::function<void(const CopyReport&)>& progress = {});

}  // namespace arbor::selfplay
