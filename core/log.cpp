#include "core/log.h"

#include <atomic>
#include <cstdio>
#include <mutex>

namespace arbor::log {

namespace {
std::atomic<Level> g_level{Level::kWarn};
std::mutex g_mutex;
constexpr const char* kNames[] = {"debug", "info", "warn", "error"};
}  // namespace

void set_level(Level l) { g_level.store(l); }
Level level() { return g_level.load(); }

void write(Level l, std::string_view message) {
  if (l < g_level.load(std::memory_order_relaxed) || l == Level::kOff) return;
  std::lock_guard lock(g_mutex);
  std::fprintf(stderr, "[%s] %.*s\n", kNames[static_cast<int>(l)], static_cast<int>(message.size()),
               message.data());
}

}  // namespace arbor::log
