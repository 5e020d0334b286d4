// A vector with its capacity in the type: no heap allocation, so hot paths
// (move generation, playouts) can hold lists on the stack.
#pragma once

#include <array>
#include <cstddef>

#include "core/check.h"

namespace arbor {

template <class T, std::size_t N>
class FixedVector {
 public:
  using value_type = T;
  using iterator = T*;
  using const_iterator = const T*;

  void push_back(const T& v) {
    ARBOR_DCHECK_LT(size_, N);
    data_[size_++] = v;
  }
  void pop_back() {
    ARBOR_DCHECK_GT(size_, 0u);
    --size_;
  }
  void clear() { size_ = 0; }
  void resize(std::size_t n) {
    ARBOR_DCHECK_LE(n, N);
    size_ = n;
  }

  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] bool empty() const { return size_ == 0; }
  static constexpr std::size_t capacity() { return N; }

  T& operator[](std::size_t i) {
    ARBOR_DCHECK_LT(i, size_);
    return data_[i];
  }
  const T& operator[](std::size_t i) const {
    ARBOR_DCHECK_LT(i, size_);
    return data_[i];
  }
  T& back() { return (*this)[size_ - 1]; }
  const T& back() const { return (*this)[size_ - 1]; }

  T* begin() { return data_.data(); }
  T* end() { return data_.data() + size_; }
  const T* begin() const { return data_.data(); }
  const T* end() const { return data_.data() + size_; }
  T* data() { return data_.data(); }
  const T* data() const { return data_.data(); }

 private:
  std::array<T, N> data_{};
  std::size_t size_ = 0;
};

}  // namespace arbor
