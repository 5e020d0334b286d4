// A vector with its capacity in the type: no heap allocation, so hot paths
// (move generation, playouts) can hold lists on the stack.
#pragma once

#include <algorithm>
#include <cstddef>
#include <type_traits>

#include "core/check.h"

namespace arbor {

template <class T, std::size_t N>
class FixedVector {
  static_assert(std::is_trivially_copyable_v<T>, "FixedVector holds plain values");

 public:
  using value_type = T;

  FixedVector() = default;
  // Copies only the used prefix: a game history with room for a thousand
  // moves costs what it holds, not what it could hold.
  FixedVector(const FixedVector& other) : size_(other.size_) {
    std::copy(other.data_, other.data_ + size_, data_);
  }
  FixedVector& operator=(const FixedVector& other) {
    size_ = other.size_;
    std::copy(other.data_, other.data_ + size_, data_);
    return *this;
  }
  bool operator==(const FixedVector& other) const {
    return size_ == other.size_ && std::equal(data_, data_ + size_, other.data_);
  }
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

  T* begin() { return data_; }
  T* end() { return data_ + size_; }
  const T* begin() const { return data_; }
  const T* end() const { return data_ + size_; }
  T* data() { return data_; }
  const T* data() const { return data_; }

 private:
  // Left uninitialised on purpose: only the first size_ elements are live.
  T data_[N];
  std::size_t size_ = 0;
};

}  // namespace arbor
