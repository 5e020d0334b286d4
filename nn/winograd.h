// 3x3 "same" convolutions (stride 1, zero padding 1) by Winograd's minimal
// filtering F(m x m, 3 x 3): per output tile of m x m, the products shrink
// from 9 m^2 to (m + 2)^2 per channel pair, and the rest is one GEMM per
// transformed position. Used by training (forward, backward data, backward
// weights) and by inference (with a fused bias / residual / ReLU epilogue).
//
// Layout: activations are row-major [n * height * width][channels], the
// position index running fastest over width. Weights are [cout][cin][3][3].
#pragma once

#include <span>
#include <type_traits>

#include <vector>
#include "nn/buffer.h"

namespace arbor::nn {

// Transform matrices of F(m, 3), built by Toom-Cook from interpolation points.
struct WinogradMatrices {
  int m = 0;
  int alpha = 0;           // m + 2
  std::vector<double> at;  // m x alpha   (output transform A^T)
  std::vector<double> g;   // alpha x 3   (filter transform G)
  std::vector<double> bt;  // alpha x alpha (input transform B^T)
};
WinogradMatrices winograd_matrices(int m);

// The tile size with the fewest multiplications for a board (ties: smaller m).
int best_winograd_tile(int height, int width);

struct ConvEpilogue {
  const float* bias = nullptr;      // [cout]
  const float* residual = nullptr;  // same layout as the output
  bool relu = false;
};

template <class T>
class Conv3x3 {
 public:
  Conv3x3() = default;
  Conv3x3(int cin, int cout, int height, int width, int tile = 0);

  int cin() const { return cin_; }
  int cout() const { return cout_; }
  int tile() const { return mats_.m; }

  // Transforms [cout][cin][3][3] weights; call again after every update.
  void set_weights(std::span<const T> weights);

  // y = conv(x), then the epilogue (float only) per element. These entries
  // run in the caller's code: the sanitizer builds leave the kernels below
  // uninstrumented (nn/CMakeLists.txt), so each buffer's ends are read here.
  void forward(const T* x, int n, T* y) const {
    touch_ends(x, values(n, cin_));
    touch_ends<T>(y, values(n, cout_));
    forward_kernel(x, n, y);
  }
  void forward(const T* x, int n, T* y,
               const ConvEpilogue& epilogue) const requires std::is_same_v<T, float> {
    touch_ends(x, values(n, cin_));
    touch_ends<T>(y, values(n, cout_));
    if (epilogue.bias) touch_ends(epilogue.bias, static_cast<std::size_t>(cout_));
    if (epilogue.residual) touch_ends(epilogue.residual, values(n, cout_));
    // Clang instantiates this entry for double too, by the explicit
    // instantiation of Conv3x3<double>, in spite of its constraint.
    if constexpr (std::is_same_v<T, float>) forward_kernel(x, n, y, epilogue);
  }
  // dw += dLoss/dweights given the layer's input x and the output gradient dy.
  void backward_weights(const T* x, const T* dy, int n, T* dw) const {
    touch_ends(x, values(n, cin_));
    touch_ends(dy, values(n, cout_));
    touch_ends<T>(dw, static_cast<std::size_t>(cout_) * cin_ * 9);
    backward_weights_kernel(x, dy, n, dw);
  }

  // The convolution whose forward is this one's gradient with respect to its
  // input: weights flipped in space, cin and cout swapped.
  static Buffer<T> transposed_weights(std::span<const T> weights, int cin, int cout);

 private:
  std::size_t values(int n, int channels) const {
    return static_cast<std::size_t>(n) * height_ * width_ * channels;
  }
  void forward_kernel(const T* x, int n, T* y) const;
  void forward_kernel(const T* x, int n, T* y,
                      const ConvEpilogue& epilogue) const requires std::is_same_v<T, float>;
  void backward_weights_kernel(const T* x, const T* dy, int n, T* dw) const;

  // The transformed input and the GEMM products go to per-thread scratch
  // shared by every layer: sized by the first call, then never allocated.
  struct Scratch {
    Buffer<T> v, m;
  };
  static Scratch& scratch();
  void input_transform(const T* x, int first, int count, int channels) const;  // to scratch().v
  void multiply(int tiles) const;                                              // to scratch().m
  template <class Store>
  void output_transform(int first, int count, Store&& store) const;
  template <class Store>
  void run(const T* x, int n, Store&& store) const;

  int cin_ = 0, cout_ = 0, height_ = 0, width_ = 0;
  int tiles_y_ = 0, tiles_x_ = 0;
  WinogradMatrices mats_;
  Buffer<T> g_;  // mats_.g in T (set_weights, backward_weights)
  Buffer<T> u_;  // [alpha^2][cin][cout]
};

extern template class Conv3x3<float>;
extern template class Conv3x3<double>;

}  // namespace arbor::nn
