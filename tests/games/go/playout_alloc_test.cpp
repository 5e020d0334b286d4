// The playout loop and the search-side state copy must not allocate: a
// global operator new that counts is the check.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "games/go/state.h"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace arbor {
namespace {

TEST(GoPlayoutAllocation, PlayoutsAndStateCopiesAllocateNothing) {
  go::State root(9);
  Rng rng(5);
  root.apply(*root.parse_action("E5"));
  const long before = g_allocations.load();
  long total = 0;
  for (int k = 0; k < 200; ++k) {
    go::State s = root;  // what a search does per playout
    s.apply(*s.parse_action("C3"));
    total += static_cast<long>(s.playout(rng)[0]);
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_NE(total, 1000);  // use the result
}

}  // namespace
}  // namespace arbor
