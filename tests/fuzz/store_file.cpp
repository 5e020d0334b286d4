// A store opened on a damaged database file: the bytes of a real SQLite
// store, mutated, opened and read through every query the loop and the
// trainer make, then written to. Beyond "no crash": damage is a
// StoreError, never another failure; and a game is stored whole or not at
// all: the count of games after a write is the count before plus one if
// the write succeeded, the same if it failed.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/rng.h"
#include "selfplay/store.h"
#include "tests/fuzz/check.h"

namespace {

using namespace arbor;
using namespace arbor::selfplay;

// In memory where the system has a tmpfs: a file a run is many thousands.
std::string scratch_path() {
  const std::filesystem::path shm = "/dev/shm";
  const std::filesystem::path dir =
      std::filesystem::is_directory(shm) ? shm : std::filesystem::temp_directory_path();
  return (dir / ("arbor-fuzz-store-" + std::to_string(::getpid()) + ".sqlite")).string();
}

void remove_store(const std::string& path) {
  for (const char* suffix : {"", "-wal", "-shm", "-journal"}) std::remove((path + suffix).c_str());
}

// Every read the loop, the trainer and `arbor report` make.
void read_everything(Store& store) {
  store.run();
  store.game_count();
  store.sample_count();
  Rng rng(1);
  store.sample_window(1000, 16, rng);
  store.games_after(0, 64);
  store.no_resign_traces(64);
  for (const ModelRow& m : store.all_models()) store.model_weights(m.id);
  store.latest_model();
  store.best_model();
  store.training_logs();
  store.gate_results();
  std::vector<std::int64_t> ids = store.sample_ids(kSelfplaySource, Split::kAll);
  if (ids.size() > 16) ids.resize(16);
  store.samples_by_id(ids);
}

GameRecord small_game() {
  GameRecord g;
  g.seed = 3;
  g.worker = "fuzz";
  g.result = 1;
  g.moves = {4, 0, 8};
  for (int ply = 0; ply < 3; ++ply)
    g.samples.push_back({ply, {{g.moves[ply], 1.0f}}, 1, ply % 2, 0});
  return g;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = scratch_path();
  remove_store(path);
  {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    auto store = open_store(path, false);
    try {
      read_everything(*store);
    } catch (const StoreError&) {
    }
    std::int64_t before = -1;
    try {
      before = store->game_count();
    } catch (const StoreError&) {
    }
    bool stored = false;
    try {
      store->add_game(small_game());
      stored = true;
    } catch (const StoreError&) {
    }
    if (before >= 0) {
      std::int64_t after = -1;
      try {
        after = store->game_count();
      } catch (const StoreError&) {
      }
      if (after >= 0)
        fuzz::require(after == before + (stored ? 1 : 0),
                      "a game was stored in part, or a stored game was lost: " +
                          std::to_string(before) + " games, then " + std::to_string(after));
    }
  } catch (const StoreError&) {
  }
  remove_store(path);
  return 0;
}
