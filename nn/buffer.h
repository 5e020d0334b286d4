// Storage for tensors and scratch, aligned to 64 bytes. Eigen's vectorised
// kernels peel unaligned heads, so the order of floating-point sums (hence
// the last bits of every result) would otherwise depend on where malloc put
// the data; with one alignment everywhere, a seed gives the same weights on
// every run.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

namespace arbor::nn {

// Reads the first and last of `n` values at `data`. The sanitizer builds
// leave nn/'s hot kernels uninstrumented (nn/CMakeLists.txt); their inline
// entries call this in the caller's instrumented code, so a buffer too
// short for what is passed is still reported where it is passed.
template <class T>
void touch_ends(const T* data, std::size_t n) {
  if (n == 0) return;
  [[maybe_unused]] volatile T first = data[0];
  [[maybe_unused]] volatile T last = data[n - 1];
}

template <class T>
struct AlignedAllocator {
  using value_type = T;
  static constexpr std::size_t kAlignment = 64;

  AlignedAllocator() = default;
  template <class U>
  AlignedAllocator(const AlignedAllocator<U>&) {}

  T* allocate(std::size_t n) {
    const std::size_t bytes = (n * sizeof(T) + kAlignment - 1) / kAlignment * kAlignment;
    void* p = std::aligned_alloc(kAlignment, bytes == 0 ? kAlignment : bytes);
    if (!p) throw std::bad_alloc();
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t) { std::free(p); }

  template <class U>
  bool operator==(const AlignedAllocator<U>&) const {
    return true;
  }
};

template <class T>
using Buffer = std::vector<T, AlignedAllocator<T>>;

}  // namespace arbor::nn
