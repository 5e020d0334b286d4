#include <bit>
#include <ctime>
#include <filesystem>
#include <sstream>

#include "selfplay/postgres.h"
#include "selfplay/store.h"
#include "selfplay/store_rows.h"

namespace arbor::selfplay {

namespace rows {

std::string now_utc() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string join_moves(const std::vector<int>& moves) {
  std::string s;
  for (std::size_t i = 0; i < moves.size(); ++i) s += (i ? " " : "") + std::to_string(moves[i]);
  return s;
}

int schema_version_of(const std::string& text, const std::string& where) {
  int version = -1;
  std::size_t used = 0;
  try {
    version = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || version < 0)
    throw StoreError(where + ": schema version '" + text + "' is not a number (a damaged store?)");
  return version;
}

std::vector<int> split_moves(const std::string& s, const std::string& where) {
  std::vector<int> out;
  std::istringstream in(s);
  std::string tok;
  while (in >> tok) {
    try {
      std::size_t used = 0;
      out.push_back(std::stoi(tok, &used));
      if (used != tok.size()) throw std::invalid_argument(tok);
    } catch (const std::exception&) {
      throw StoreError(where + ": damaged move list ('" + tok + "')");
    }
  }
  return out;
}

void split_at_sample(const std::string& moves, std::int64_t ply, std::int64_t sample,
                     const std::string& where, std::vector<int>& before, std::vector<int>& after) {
  before = split_moves(moves, where);
  if (ply < 0 || static_cast<std::size_t>(ply) > before.size())
    throw StoreError(where + ": sample " + std::to_string(sample) + " lies beyond its game");
  after.assign(before.begin() + static_cast<std::ptrdiff_t>(ply), before.end());
  before.resize(static_cast<std::size_t>(ply));
}

std::vector<std::int64_t> window_picks(std::int64_t low, std::int64_t top, int n, Rng& rng) {
  // Only a damaged store (a corrupt index, ids rewritten) has its newest id
  // below the window's oldest.
  if (top < low)
    throw StoreError("the samples' ids run from " + std::to_string(low) + " down to " +
                     std::to_string(top) + ": the store is damaged");
  std::vector<std::int64_t> out;
  out.reserve(static_cast<std::size_t>(std::max(n, 0)));
  const auto span = static_cast<std::uint64_t>(top - low + 1);
  for (int i = 0; i < n; ++i) out.push_back(low + static_cast<std::int64_t>(rng.next() % span));
  return out;
}

}  // namespace rows

std::string encode_policy(const std::vector<std::pair<int, float>>& policy) {
  std::string out;
  out.reserve(policy.size() * 6);
  for (const auto& [a, p] : policy) {
    out.push_back(static_cast<char>(a & 0xFF));
    out.push_back(static_cast<char>((a >> 8) & 0xFF));
    const auto bits = std::bit_cast<std::uint32_t>(p);
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((bits >> (8 * i)) & 0xFF));
  }
  return out;
}

std::vector<std::pair<int, float>> decode_policy(const std::string& blob) {
  if (blob.size() % 6 != 0)
    throw StoreError("damaged policy blob (" + std::to_string(blob.size()) + " bytes)");
  std::vector<std::pair<int, float>> out;
  for (std::size_t i = 0; i < blob.size(); i += 6) {
    const auto b = [&](std::size_t k) {
      return static_cast<std::uint32_t>(static_cast<unsigned char>(blob[i + k]));
    };
    const int a = static_cast<int>(b(0) | (b(1) << 8));
    const std::uint32_t bits = b(2) | (b(3) << 8) | (b(4) << 16) | (b(5) << 24);
    out.emplace_back(a, std::bit_cast<float>(bits));
  }
  return out;
}

bool is_postgres_location(const std::string& location) {
  return location.starts_with("postgresql://") || location.starts_with("postgres://");
}

std::string store_name(const std::string& location) {
  if (is_postgres_location(location)) return pg_database_name(location);
  return std::filesystem::path(location).stem().string();
}

namespace {

void require_known_scheme(const std::string& location) {
  if (location.find("://") != std::string::npos && !is_postgres_location(location))
    throw StoreError(location +
                     ": not a store location (a SQLite file path, or postgresql://... for a "
                     "PostgreSQL server)");
}

}  // namespace

std::unique_ptr<Store> open_store(const std::string& location, bool create) {
  require_known_scheme(location);
  return is_postgres_location(location) ? rows::open_postgres(location)
                                        : rows::open_sqlite(location, create);
}

std::unique_ptr<Store> open_store_read_only(const std::string& location) {
  require_known_scheme(location);
  return is_postgres_location(location) ? rows::open_postgres_read_only(location)
                                        : rows::open_sqlite_read_only(location);
}

}  // namespace arbor::selfplay
