#include "nn/winograd.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <utility>

#include "core/check.h"
#include "nn/gemm.h"

namespace arbor::nn {
namespace {

// The target's vector width in floats and the accumulator vectors one GEMM
// row can keep in registers beside the others (32 zmm, 16 ymm or 16 xmm).
#if defined(__AVX512F__)
constexpr int kVecFloats = 16, kBlockVecs = 4;
#elif defined(__AVX__)
constexpr int kVecFloats = 8, kBlockVecs = 2;
#else
constexpr int kVecFloats = 4, kBlockVecs = 2;
#endif

// Interpolation points (the last one, infinity, is implicit). Small points
// with reciprocals keep the fp32 error near that of direct convolution.
template <int M>
constexpr std::array<double, M + 1> kPoints = [] {
  if constexpr (M == 2)
    return std::array<double, 3>{0.0, 1.0, -1.0};
  else if constexpr (M == 3)
    return std::array<double, 4>{0.0, 1.0, -1.0, 0.5};
  else
    return std::array<double, 5>{0.0, 1.0, -1.0, 2.0, -2.0};
}();

// The transform matrices as compile-time constants, so that the tile
// kernels below drop their zero terms and fold their unit ones.
template <int M>
struct Tables {
  static constexpr int A = M + 2;
  std::array<double, M * A> at{};
  std::array<double, A * 3> g{};
  std::array<double, A * A> bt{};
};

constexpr double power(double x, int k) {
  double r = 1;
  for (int i = 0; i < k; ++i) r *= x;
  return r;
}

// Correlation y = A^T [(G g) . (B^T d)] is the transpose of the Toom-Cook
// polynomial product: A^T evaluates at the points, B^T holds the Lagrange
// numerators, G the filter values divided by the Lagrange denominators.
template <int M>
constexpr Tables<M> make_tables() {
  constexpr int A = M + 2, finite = A - 1;
  constexpr auto p = kPoints<M>;
  Tables<M> t;
  for (int i = 0; i < M; ++i) {
    for (int j = 0; j < finite; ++j) t.at[i * A + j] = power(p[j], i);
    t.at[i * A + finite] = i == M - 1 ? 1.0 : 0.0;
  }
  for (int j = 0; j < finite; ++j) {
    double denom = 1.0;
    for (int l = 0; l < finite; ++l)
      if (l != j) denom *= p[j] - p[l];
    for (int k = 0; k < 3; ++k) t.g[j * 3 + k] = power(p[j], k) / denom;
  }
  t.g[finite * 3 + 2] = 1.0;
  // Row j of B^T: coefficients (lowest power first) of prod_{l != j} (x - p_l);
  // the last row takes the product over all points.
  for (int j = 0; j <= finite; ++j) {
    std::array<double, A + 1> c{};
    c[0] = 1.0;
    int degree = 0;
    for (int l = 0; l < finite; ++l) {
      if (l == j) continue;
      for (int i = degree + 1; i >= 1; --i) c[i] = c[i - 1] - p[l] * c[i];
      c[0] = -p[l] * c[0];
      ++degree;
    }
    for (int i = 0; i < A; ++i) t.bt[j * A + i] = c[i];
  }
  return t;
}

template <int M>
constexpr Tables<M> kTables = make_tables<M>();

// Scratch only grows: resizing down and up again would zero the regrown part.
template <class T>
void grow(Buffer<T>& v, std::size_t n) {
  if (v.size() < n) v.resize(n);
}

template <int N, class F>
constexpr void static_for(F&& f) {
  [&]<int... I>(std::integer_sequence<int, I...>) { (f(std::integral_constant<int, I>{}), ...); }
  (std::make_integer_sequence<int, N>{});
}

}  // namespace

WinogradMatrices winograd_matrices(int m) {
  ARBOR_CHECK(m >= 2 && m <= 4);
  WinogradMatrices w;
  auto copy = [&](const auto& t) {
    w.m = m;
    w.alpha = m + 2;
    w.at.assign(t.at.begin(), t.at.end());
    w.g.assign(t.g.begin(), t.g.end());
    w.bt.assign(t.bt.begin(), t.bt.end());
  };
  if (m == 2) copy(kTables<2>);
  if (m == 3) copy(kTables<3>);
  if (m == 4) copy(kTables<4>);
  return w;
}

int best_winograd_tile(int height, int width) {
  int best = 2;
  long best_cost = -1;
  for (int m = 2; m <= 4; ++m) {
    const long tiles = static_cast<long>((height + m - 1) / m) * ((width + m - 1) / m);
    const long cost = tiles * (m + 2) * (m + 2);
    if (best_cost < 0 || cost < best_cost) {
      best = m;
      best_cost = cost;
    }
  }
  return best;
}

template <class T>
Conv3x3<T>::Conv3x3(int cin, int cout, int height, int width, int tile)
    : cin_(cin), cout_(cout), height_(height), width_(width) {
  ARBOR_CHECK(cin > 0 && cout > 0 && height > 0 && width > 0);
  mats_ = winograd_matrices(tile > 0 ? tile : best_winograd_tile(height, width));
  tiles_y_ = (height + mats_.m - 1) / mats_.m;
  tiles_x_ = (width + mats_.m - 1) / mats_.m;
  g_.assign(mats_.g.begin(), mats_.g.end());
  u_.assign(static_cast<std::size_t>(mats_.alpha * mats_.alpha * cin * cout), T(0));
}

// U[xi] = G w G^T for every channel pair, as 9 weighted sums of the
// [cin][cout] planes of w, so that the inner loops run over contiguous memory.
template <class T>
void Conv3x3<T>::set_weights(std::span<const T> weights) {
  ARBOR_CHECK_EQ(weights.size(), static_cast<std::size_t>(cout_ * cin_ * 9));
  const int a = mats_.alpha;
  const auto plane = static_cast<std::size_t>(cin_) * cout_;
  thread_local Buffer<T> planes;
  grow(planes, 9 * plane);
  for (int co = 0; co < cout_; ++co)
    for (int ci = 0; ci < cin_; ++ci)
      for (int k = 0; k < 9; ++k)
        planes[k * plane + static_cast<std::size_t>(ci) * cout_ + co] =
            weights[(co * cin_ + ci) * 9 + k];
  for (int i = 0; i < a; ++i)
    for (int j = 0; j < a; ++j) {
      T* dst = u_.data() + static_cast<std::size_t>(i * a + j) * plane;
      std::fill(dst, dst + plane, T(0));
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l) {
          const T coef = g_[i * 3 + k] * g_[j * 3 + l];
          if (coef == T(0)) continue;
          const T* src = planes.data() + (k * 3 + l) * plane;
          for (std::size_t e = 0; e < plane; ++e) dst[e] += coef * src[e];
        }
    }
}

template <class T>
Buffer<T> Conv3x3<T>::transposed_weights(std::span<const T> weights, int cin, int cout) {
  Buffer<T> out(weights.size());
  for (int co = 0; co < cout; ++co)
    for (int ci = 0; ci < cin; ++ci)
      for (int k = 0; k < 9; ++k)
        out[(ci * cout + co) * 9 + (8 - k)] = weights[(co * cin + ci) * 9 + k];
  return out;
}

template <class T>
typename Conv3x3<T>::Scratch& Conv3x3<T>::scratch() {
  thread_local Scratch s;
  return s;
}

#ifndef ARBOR_NN_EIGEN_GEMM
namespace {

// A register-blocked product for the Winograd GEMMs, which are small (a few
// dozen rows by 64 x 64): out[rows][n] = v[rows][k] u[k][n], n a multiple of
// 16. Rows come R at a time and columns kBlockCols at a time, with every
// accumulator in a vector register; no packing, unlike a general GEMM,
// because u (one layer's transformed weights at one position) already sits
// in cache in exactly the order the loop reads it. The block follows the
// target's registers (6 x 4 zmm with AVX-512, 6 x 2 ymm with AVX, 6 x 2 xmm
// otherwise): a block too big for them spills every accumulator to memory on
// every step (the AVX-512 block ran 5.6 times slower on an AVX2 CPU).
constexpr int kBlockCols = kVecFloats * kBlockVecs;
static_assert(16 % kVecFloats == 0, "n, a multiple of 16, must split into whole vectors");
using Vec = float __attribute__((vector_size(kVecFloats * sizeof(float))));

template <int R, int NV>
void gemm_block(const float* v, const float* u, float* out, int k, int n) {
  Vec acc[R][NV] = {};
  for (int kk = 0; kk < k; ++kk) {
    Vec b[NV];
    for (int j = 0; j < NV; ++j)
      std::memcpy(&b[j], u + static_cast<std::size_t>(kk) * n + kVecFloats * j, sizeof(Vec));
    for (int i = 0; i < R; ++i) {
      const float a = v[static_cast<std::size_t>(i) * k + kk];
      for (int j = 0; j < NV; ++j) acc[i][j] += a * b[j];
    }
  }
  for (int i = 0; i < R; ++i)
    for (int j = 0; j < NV; ++j)
      std::memcpy(out + static_cast<std::size_t>(i) * n + kVecFloats * j, &acc[i][j], sizeof(Vec));
}

template <int R>
void gemm_rows(const float* v, const float* u, float* out, int k, int n) {
  int c = 0;
  for (; c + kBlockCols <= n; c += kBlockCols) gemm_block<R, kBlockVecs>(v, u + c, out + c, k, n);
  for (; c < n; c += kVecFloats) gemm_block<R, 1>(v, u + c, out + c, k, n);
}

void small_gemm(const float* v, const float* u, float* out, int rows, int k, int n) {
  constexpr int kRows = 6;
  int r = 0;
  for (; r + kRows <= rows; r += kRows)
    gemm_rows<kRows>(v + static_cast<std::size_t>(r) * k, u, out + static_cast<std::size_t>(r) * n,
                     k, n);
  const float* vr = v + static_cast<std::size_t>(r) * k;
  float* outr = out + static_cast<std::size_t>(r) * n;
  switch (rows - r) {
    case 5:
      gemm_rows<5>(vr, u, outr, k, n);
      break;
    case 4:
      gemm_rows<4>(vr, u, outr, k, n);
      break;
    case 3:
      gemm_rows<3>(vr, u, outr, k, n);
      break;
    case 2:
      gemm_rows<2>(vr, u, outr, k, n);
      break;
    case 1:
      gemm_rows<1>(vr, u, outr, k, n);
      break;
    default:
      break;
  }
}

}  // namespace
#endif

// m[xi] = v[xi] u[xi] for every transformed position xi.
template <class T>
void Conv3x3<T>::multiply(int tiles) const {
  Scratch& sc = scratch();
  const int a2 = mats_.alpha * mats_.alpha;
  grow(sc.m, static_cast<std::size_t>(a2) * tiles * cout_);
  // ARBOR_NN_EIGEN_GEMM: Eigen's GEMM throughout, for the benchmark that
  // asks whether Eigen's threading pays (bench/nn_threads_bench.cpp).
#ifndef ARBOR_NN_EIGEN_GEMM
  if constexpr (std::is_same_v<T, float>) {
    if (cout_ % 16 == 0) {
      for (int xi = 0; xi < a2; ++xi)
        small_gemm(sc.v.data() + static_cast<std::size_t>(xi) * tiles * cin_,
                   u_.data() + static_cast<std::size_t>(xi) * cin_ * cout_,
                   sc.m.data() + static_cast<std::size_t>(xi) * tiles * cout_, tiles, cin_, cout_);
      return;
    }
  }
#endif
  for (int xi = 0; xi < a2; ++xi)
    set_product<T>({sc.m.data() + static_cast<std::size_t>(xi) * tiles * cout_, tiles, cout_},
                   {sc.v.data() + static_cast<std::size_t>(xi) * tiles * cin_, tiles, cin_},
                   {u_.data() + static_cast<std::size_t>(xi) * cin_ * cout_, cin_, cout_});
}

namespace {

// The transforms run on blocks of kLanes channels with the tile held in
// fixed-size arrays, so that the compiler keeps them in vector registers;
// one vector a block (16 lanes on an AVX2 CPU ran 1.6 times slower).
constexpr int kLanes = kVecFloats;

template <class T, int M, int L>
void input_tile(const T* const* src, T* v, std::size_t xi_stride) {
  constexpr int A = M + 2;
  constexpr auto& bt = kTables<M>.bt;
  T d[A][A][L];
  for (int i = 0; i < A; ++i)
    for (int j = 0; j < A; ++j) {
      const T* p = src[i * A + j];
      if (p)
        for (int l = 0; l < L; ++l) d[i][j][l] = p[l];
      else
        for (int l = 0; l < L; ++l) d[i][j][l] = T(0);
    }
  T tmp[A][A][L] = {};
  static_for<A>([&](auto r) {
    static_for<A>([&](auto i) {
      constexpr double coef = bt[decltype(r)::value * A + decltype(i)::value];
      if constexpr (coef != 0.0)
        for (int j = 0; j < A; ++j)
          for (int l = 0; l < L; ++l) tmp[r][j][l] += T(coef) * d[i][j][l];
    });
  });
  static_for<A>([&](auto q) {
    for (int r = 0; r < A; ++r) {
      T out[L] = {};
      static_for<A>([&](auto j) {
        constexpr double coef = bt[decltype(q)::value * A + decltype(j)::value];
        if constexpr (coef != 0.0)
          for (int l = 0; l < L; ++l) out[l] += T(coef) * tmp[r][j][l];
      });
      T* dst = v + static_cast<std::size_t>(r * A + q) * xi_stride;
      for (int l = 0; l < L; ++l) dst[l] = out[l];
    }
  });
}

// Y = A^T M A for one tile and channel block; store(i, j, values) gets the
// rows x cols in-board outputs.
template <class T, int M, int L, class Store>
void output_tile(const T* src, std::size_t xi_stride, int rows, int cols, Store&& store) {
  constexpr int A = M + 2;
  constexpr auto& at = kTables<M>.at;
  T tmp[M][A][L] = {};
  static_for<A>([&](auto r) {
    for (int q = 0; q < A; ++q) {
      const T* p = src + static_cast<std::size_t>(decltype(r)::value * A + q) * xi_stride;
      static_for<M>([&](auto i) {
        constexpr double coef = at[decltype(i)::value * A + decltype(r)::value];
        if constexpr (coef != 0.0)
          for (int l = 0; l < L; ++l) tmp[i][q][l] += T(coef) * p[l];
      });
    }
  });
  for (int i = 0; i < rows; ++i)
    static_for<M>([&](auto j) {
      if (j >= cols) return;
      T out[L] = {};
      static_for<A>([&](auto q) {
        constexpr double coef = at[decltype(j)::value * A + decltype(q)::value];
        if constexpr (coef != 0.0)
          for (int l = 0; l < L; ++l) out[l] += T(coef) * tmp[i][q][l];
      });
      store(i, j, out);
    });
}

// dM = A dY A^T for one tile and channel block (the adjoint of output_tile);
// src holds M x M pointers, null outside the board.
template <class T, int M, int L>
void output_adjoint_tile(const T* const* src, T* dm, std::size_t xi_stride) {
  constexpr int A = M + 2;
  constexpr auto& at = kTables<M>.at;
  T tmp[A][M][L] = {};
  static_for<M>([&](auto i) {
    for (int j = 0; j < M; ++j) {
      const T* p = src[decltype(i)::value * M + j];
      if (!p) continue;
      static_for<A>([&](auto r) {
        constexpr double coef = at[decltype(i)::value * A + decltype(r)::value];
        if constexpr (coef != 0.0)
          for (int l = 0; l < L; ++l) tmp[r][j][l] += T(coef) * p[l];
      });
    }
  });
  static_for<A>([&](auto q) {
    for (int r = 0; r < A; ++r) {
      T out[L] = {};
      static_for<M>([&](auto j) {
        constexpr double coef = at[decltype(j)::value * A + decltype(q)::value];
        if constexpr (coef != 0.0)
          for (int l = 0; l < L; ++l) out[l] += T(coef) * tmp[r][j][l];
      });
      T* dst = dm + static_cast<std::size_t>(r * A + q) * xi_stride;
      for (int l = 0; l < L; ++l) dst[l] = out[l];
    }
  });
}

// Calls f(c0, lanes) over the channels: blocks of kLanes, then single
// channels, each with its width as a compile-time constant.
template <class F>
void for_channel_blocks(int channels, F&& f) {
  int c0 = 0;
  for (; c0 + kLanes <= channels; c0 += kLanes) f(c0, std::integral_constant<int, kLanes>{});
  for (; c0 < channels; ++c0) f(c0, std::integral_constant<int, 1>{});
}

template <class F>
void dispatch_tile(int m, F&& f) {
  switch (m) {
    case 2:
      f(std::integral_constant<int, 2>{});
      break;
    case 3:
      f(std::integral_constant<int, 3>{});
      break;
    case 4:
      f(std::integral_constant<int, 4>{});
      break;
    default:
      ARBOR_CHECK(m >= 2 && m <= 4);
  }
}

}  // namespace

// Tiles are processed in blocks of this many so that the transformed input,
// the products and the layer's U stay in the core's L2 cache.
constexpr int kTileBlock = 48;

// v[(xi * count + t - first) * channels + c] = (B^T d_t B)[xi] for the
// tiles first .. first + count - 1.
template <class T>
void Conv3x3<T>::input_transform(const T* x, int first, int count, int channels) const {
  const int m = mats_.m, per_sample = tiles_y_ * tiles_x_;
  grow(scratch().v, static_cast<std::size_t>(mats_.alpha * mats_.alpha) * count * channels);
  T* v = scratch().v.data();
  const std::size_t stride = static_cast<std::size_t>(count) * channels;
  dispatch_tile(m, [&](auto tile) {
    constexpr int M = decltype(tile)::value, A = M + 2;
    const T* src[A * A];
    for (int k = 0; k < count; ++k) {
      const int t = first + k, s = t / per_sample, ty = t % per_sample / tiles_x_,
                tx = t % tiles_x_;
      for (int i = 0; i < A; ++i)
        for (int j = 0; j < A; ++j) {
          const int yy = ty * M - 1 + i, xx = tx * M - 1 + j;
          src[i * A + j] =
              yy < 0 || yy >= height_ || xx < 0 || xx >= width_
                  ? nullptr
                  : x + (static_cast<std::size_t>(s * height_ + yy) * width_ + xx) * channels;
        }
      for_channel_blocks(channels, [&](int c0, auto lanes) {
        const T* shifted[A * A];
        for (int e = 0; e < A * A; ++e) shifted[e] = src[e] ? src[e] + c0 : nullptr;
        input_tile<T, M, lanes()>(shifted, v + static_cast<std::size_t>(k) * channels + c0, stride);
      });
    }
  });
}

// Y = A^T M A for the tiles first .. first + count - 1; store(position, c0,
// lanes, values) receives each in-board output position's channel block.
template <class T>
template <class Store>
void Conv3x3<T>::output_transform(int first, int count, Store&& store) const {
  const int per_sample = tiles_y_ * tiles_x_;
  const T* mbuf = scratch().m.data();
  const std::size_t stride = static_cast<std::size_t>(count) * cout_;
  dispatch_tile(mats_.m, [&](auto tile) {
    constexpr int M = decltype(tile)::value;
    for (int k = 0; k < count; ++k) {
      const int t = first + k, s = t / per_sample, ty = t % per_sample / tiles_x_,
                tx = t % tiles_x_;
      const int rows = std::min(M, height_ - ty * M), cols = std::min(M, width_ - tx * M);
      for_channel_blocks(cout_, [&](int c0, auto lanes) {
        output_tile<T, M, lanes()>(
            mbuf + static_cast<std::size_t>(k) * cout_ + c0, stride, rows, cols,
            [&](int i, int j, const T* values) {
              store(static_cast<std::size_t>(s * height_ + ty * M + i) * width_ + tx * M + j, c0,
                    lanes, values);
            });
      });
    }
  });
}

template <class T>
template <class Store>
void Conv3x3<T>::run(const T* x, int n, Store&& store) const {
  const int tiles = n * tiles_y_ * tiles_x_;
  for (int first = 0; first < tiles; first += kTileBlock) {
    const int count = std::min(kTileBlock, tiles - first);
    input_transform(x, first, count, cin_);
    multiply(count);
    output_transform(first, count, store);
  }
}

template <class T>
void Conv3x3<T>::forward_kernel(const T* x, int n, T* y) const {
  const int co = cout_;
  run(x, n, [&](std::size_t pos, int c0, auto lanes, const T* values) {
    std::copy_n(values, lanes(), y + pos * co + c0);
  });
}

template <class T>
void Conv3x3<T>::forward_kernel(const T* x, int n, T* y,
                                const ConvEpilogue& ep) const requires std::is_same_v<T, float> {
  const int co = cout_;
  run(x, n, [&](std::size_t pos, int c0, auto lanes, const T* values) {
    constexpr int L = lanes();
    T* dst = y + pos * co + c0;
    T out[L];
    for (int l = 0; l < L; ++l) out[l] = values[l];
    if (ep.bias)
      for (int l = 0; l < L; ++l) out[l] += ep.bias[c0 + l];
    if (ep.residual)
      for (int l = 0; l < L; ++l) out[l] += ep.residual[pos * co + c0 + l];
    if (ep.relu)
      for (int l = 0; l < L; ++l) out[l] = out[l] > T(0) ? out[l] : T(0);
    for (int l = 0; l < L; ++l) dst[l] = out[l];
  });
}

template <class T>
void Conv3x3<T>::backward_weights_kernel(const T* x, const T* dy, int n, T* dw) const {
  const int a = mats_.alpha, a2 = a * a, per_sample = tiles_y_ * tiles_x_;
  const int tiles = n * per_sample;
  Scratch& sc = scratch();
  thread_local Buffer<T> du_all;
  grow(du_all, static_cast<std::size_t>(a2) * cin_ * cout_);
  std::fill(du_all.begin(), du_all.begin() + static_cast<std::ptrdiff_t>(a2) * cin_ * cout_, T(0));
  for (int first = 0; first < tiles; first += kTileBlock) {
    const int count = std::min(kTileBlock, tiles - first);
    input_transform(x, first, count, cin_);
    grow(sc.m, static_cast<std::size_t>(a2) * count * cout_);
    // dM = A dY A^T per tile: the adjoint of the output transform.
    const std::size_t stride = static_cast<std::size_t>(count) * cout_;
    dispatch_tile(mats_.m, [&](auto tile) {
      constexpr int M = decltype(tile)::value;
      const T* src[M * M];
      for (int k = 0; k < count; ++k) {
        const int t = first + k, s = t / per_sample, ty = t % per_sample / tiles_x_,
                  tx = t % tiles_x_;
        for_channel_blocks(cout_, [&](int c0, auto lanes) {
          for (int i = 0; i < M; ++i)
            for (int j = 0; j < M; ++j) {
              const int yy = ty * M + i, xx = tx * M + j;
              src[i * M + j] =
                  yy >= height_ || xx >= width_
                      ? nullptr
                      : dy + (static_cast<std::size_t>(s * height_ + yy) * width_ + xx) * cout_ +
                            c0;
            }
          output_adjoint_tile<T, M, lanes()>(
              src, sc.m.data() + static_cast<std::size_t>(k) * cout_ + c0, stride);
        });
      }
    });
    // dU[xi] += V[xi]^T dM[xi]
    for (int xi = 0; xi < a2; ++xi)
      add_product<T>(
          {du_all.data() + static_cast<std::size_t>(xi) * cin_ * cout_, cin_, cout_},
          ConstMatrix<T>{sc.v.data() + static_cast<std::size_t>(xi) * count * cin_, count, cin_}
              .t(),
          {sc.m.data() + static_cast<std::size_t>(xi) * count * cout_, count, cout_});
  }
  // dW = G^T dU G.
  const auto plane = static_cast<std::size_t>(cin_) * cout_;
  thread_local Buffer<T> acc;
  grow(acc, plane);
  for (int k = 0; k < 3; ++k)
    for (int l = 0; l < 3; ++l) {
      std::fill(acc.begin(), acc.begin() + static_cast<std::ptrdiff_t>(plane), T(0));
      for (int r = 0; r < a; ++r)
        for (int q = 0; q < a; ++q) {
          const T coef = g_[r * 3 + k] * g_[q * 3 + l];
          if (coef == T(0)) continue;
          const T* src = du_all.data() + static_cast<std::size_t>(r * a + q) * plane;
          for (std::size_t e = 0; e < plane; ++e) acc[e] += coef * src[e];
        }
      for (int ci = 0; ci < cin_; ++ci)
        for (int co = 0; co < cout_; ++co)
          dw[(co * cin_ + ci) * 9 + k * 3 + l] += acc[static_cast<std::size_t>(ci) * cout_ + co];
    }
}

template class Conv3x3<float>;
template class Conv3x3<double>;

}  // namespace arbor::nn
