// What the store backends share: how rows spell moves and times, how the
// training window is drawn, and the constructors open_store() chooses from.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/rng.h"
#include "selfplay/store.h"

namespace arbor::selfplay::rows {

std::string now_utc();  // ISO 8601, seconds, UTC
std::string join_moves(const std::vector<int>& moves);
// The meta table's schema version; throws StoreError naming `where` when
// the text is not a version (a damaged store).
int schema_version_of(const std::string& text, const std::string& where);
// Throws StoreError naming `where` on a damaged list.
std::vector<int> split_moves(const std::string& s, const std::string& where);
// A game's moves split at a sample's `ply`: those before it (the position
// the sample was taken in) and those after it.
void split_at_sample(const std::string& moves, std::int64_t ply, std::int64_t sample,
                     const std::string& where, std::vector<int>& before, std::vector<int>& after);

// The id above which the newest `window` samples lie, for a newest id
// `top` (any value a damaged store may hold: no overflow).
inline std::int64_t window_floor(std::int64_t top, std::int64_t window) {
  return window >= 0 && top > window ? top - window : 0;
}

// The ids sample_window() reads, drawn uniformly from [low, top]: one
// sequence for both backends, so a seed draws the same samples from either.
std::vector<std::int64_t> window_picks(std::int64_t low, std::int64_t top, int n, Rng& rng);

std::unique_ptr<Store> open_sqlite(const std::string& path, bool create);
std::unique_ptr<Store> open_sqlite_read_only(const std::string& path);
std::unique_ptr<Store> open_postgres(const std::string& location);
std::unique_ptr<Store> open_postgres_read_only(const std::string& location);

}  // namespace arbor::selfplay::rows
