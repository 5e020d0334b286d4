// Winograd convolutions against direct convolution: the transform matrices
// in one dimension, then whole layers (forward, gradient by the weights,
// gradient by the input, the inference epilogue) on square and rectangular
// boards for every tile. In the AddressSanitizer build this suite runs its
// own instrumented copy of the kernels (tests/nn/CMakeLists.txt), and a
// buffer too short for a layer is reported where it is passed.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "core/rng.h"
#include "nn/winograd.h"
#include "tests/support/naive_net.h"

namespace arbor::nn {
namespace {

std::vector<double> random_vector(std::size_t n, Rng& rng) {
  std::vector<double> v(n);
  for (double& x : v) x = rng.uniform_double() * 2 - 1;
  return v;
}

TEST(Winograd, OneDimensionalTransformsComputeCorrelation) {
  Rng rng(1);
  for (int m = 2; m <= 4; ++m) {
    const WinogradMatrices w = winograd_matrices(m);
    const int a = w.alpha;
    const auto d = random_vector(static_cast<std::size_t>(a), rng);
    const auto g = random_vector(3, rng);
    std::vector<double> prod(static_cast<std::size_t>(a));
    for (int j = 0; j < a; ++j) {
      double gg = 0, dd = 0;
      for (int k = 0; k < 3; ++k) gg += w.g[j * 3 + k] * g[k];
      for (int i = 0; i < a; ++i) dd += w.bt[j * a + i] * d[i];
      prod[j] = gg * dd;
    }
    for (int i = 0; i < m; ++i) {
      double y = 0;
      for (int j = 0; j < a; ++j) y += w.at[i * a + j] * prod[j];
      const double expected = d[i] * g[0] + d[i + 1] * g[1] + d[i + 2] * g[2];
      EXPECT_NEAR(y, expected, 1e-12) << "m=" << m << " i=" << i;
    }
  }
}

TEST(Winograd, TileChoiceMinimisesMultiplications) {
  EXPECT_EQ(best_winograd_tile(9, 9), 3);    // 9 tiles of 5x5 = 225 vs 324 (m=4), 400 (m=2)
  EXPECT_EQ(best_winograd_tile(19, 19), 4);  // 25 x 36 = 900 vs 49 x 25 = 1225
  EXPECT_EQ(best_winograd_tile(15, 15), 4);  // 16 x 36 = 576 vs 625
  EXPECT_EQ(best_winograd_tile(3, 3), 3);
}

struct Case {
  int h, w, cin, cout, n, tile;
};

class WinogradConv : public ::testing::TestWithParam<Case> {};

TEST_P(WinogradConv, MatchesDirectConvolutionInDouble) {
  const Case c = GetParam();
  Rng rng(static_cast<std::uint64_t>(c.h * 1000 + c.w * 10 + c.tile));
  const auto x = random_vector(static_cast<std::size_t>(c.n) * c.h * c.w * c.cin, rng);
  const auto w = random_vector(static_cast<std::size_t>(c.cout) * c.cin * 9, rng);
  Conv3x3<double> conv(c.cin, c.cout, c.h, c.w, c.tile);
  conv.set_weights(w);
  std::vector<double> y(static_cast<std::size_t>(c.n) * c.h * c.w * c.cout);
  conv.forward(x.data(), c.n, y.data());
  const auto expected = testing::naive_conv3x3(x, w, c.n, c.h, c.w, c.cin, c.cout);
  for (std::size_t i = 0; i < y.size(); ++i) ASSERT_NEAR(y[i], expected[i], 1e-10) << i;

  // Gradients of L = sum(y . r) for a random r: by the weights,
  // dw[o][i][k] = sum r[o] x[i] at the shifted position; by the input, the
  // transposed convolution.
  const auto r = random_vector(y.size(), rng);
  std::vector<double> dw(w.size(), 0.0);
  conv.backward_weights(x.data(), r.data(), c.n, dw.data());
  for (int o = 0; o < c.cout; ++o)
    for (int i = 0; i < c.cin; ++i)
      for (int ky = 0; ky < 3; ++ky)
        for (int kx = 0; kx < 3; ++kx) {
          double sum = 0;
          for (int s = 0; s < c.n; ++s)
            for (int py = 0; py < c.h; ++py)
              for (int px = 0; px < c.w; ++px) {
                const int yy = py + ky - 1, xx = px + kx - 1;
                if (yy < 0 || yy >= c.h || xx < 0 || xx >= c.w) continue;
                sum += r[((static_cast<std::size_t>(s) * c.h + py) * c.w + px) * c.cout + o] *
                       x[((static_cast<std::size_t>(s) * c.h + yy) * c.w + xx) * c.cin + i];
              }
          ASSERT_NEAR(dw[((o * c.cin + i) * 3 + ky) * 3 + kx], sum, 1e-9);
        }
  Conv3x3<double> back(c.cout, c.cin, c.h, c.w, c.tile);
  back.set_weights(Conv3x3<double>::transposed_weights(w, c.cin, c.cout));
  std::vector<double> dx(x.size());
  back.forward(r.data(), c.n, dx.data());
  // dL/dx by finite differences is exact for a linear map: perturb one input.
  for (std::size_t k = 0; k < x.size(); k += 7) {
    auto xp = x;
    xp[k] += 1.0;
    const auto yp = testing::naive_conv3x3(xp, w, c.n, c.h, c.w, c.cin, c.cout);
    double delta = 0;
    for (std::size_t i = 0; i < y.size(); ++i) delta += (yp[i] - expected[i]) * r[i];
    ASSERT_NEAR(dx[k], delta, 1e-9) << k;
  }
}

INSTANTIATE_TEST_SUITE_P(Boards, WinogradConv,
                         ::testing::Values(Case{3, 3, 2, 3, 2, 2}, Case{3, 3, 3, 2, 1, 3},
                                           Case{5, 5, 3, 4, 2, 4}, Case{9, 9, 4, 3, 2, 3},
                                           Case{9, 9, 2, 2, 1, 2}, Case{7, 4, 3, 5, 2, 4},
                                           Case{6, 11, 2, 3, 1, 3}, Case{19, 19, 2, 2, 1, 4},
                                           Case{1, 1, 2, 2, 3, 2}),
                         [](const ::testing::TestParamInfo<Case>& param) {
                           const Case& c = param.param;
                           return std::to_string(c.h) + "x" + std::to_string(c.w) + "_c" +
                                  std::to_string(c.cin) + "to" + std::to_string(c.cout) + "_n" +
                                  std::to_string(c.n) + "_m" + std::to_string(c.tile);
                         });

TEST(Winograd, SinglePrecisionStaysWithin1e4OfDirect) {
  for (const int tile : {2, 3, 4}) {
    Rng rng(static_cast<std::uint64_t>(tile));
    const int h = 9, w = 9, c = 64, n = 2;
    const auto x = random_vector(static_cast<std::size_t>(n) * h * w * c, rng);
    auto wt = random_vector(static_cast<std::size_t>(c) * c * 9, rng);
    for (double& v : wt) v *= std::sqrt(2.0 / (9 * c));  // He scale: outputs of order 1
    Conv3x3<float> conv(c, c, h, w, tile);
    conv.set_weights(std::vector<float>(wt.begin(), wt.end()));
    const std::vector<float> xf(x.begin(), x.end());
    std::vector<float> y(xf.size());
    conv.forward(xf.data(), n, y.data());
    const auto expected = testing::naive_conv3x3(x, wt, n, h, w, c, c);
    double worst = 0;
    for (std::size_t i = 0; i < y.size(); ++i)
      worst = std::max(worst, std::abs(y[i] - expected[i]));
    EXPECT_LT(worst, 1e-4) << "tile " << tile;
  }
}

TEST(Winograd, TheEpilogueAddsBiasAndResidualThenRectifies) {
  // y = relu(conv(x) + bias + residual), against the plain forward pass
  // and the three steps by hand, on a board whose tiles overhang its edge.
  for (const int tile : {2, 3, 4}) {
    Rng rng(static_cast<std::uint64_t>(10 + tile));
    const int h = 7, w = 5, cin = 3, cout = 20, n = 2;
    const auto values = [&](std::size_t count) {
      const auto d = random_vector(count, rng);
      return std::vector<float>(d.begin(), d.end());
    };
    const std::vector<float> x = values(static_cast<std::size_t>(n) * h * w * cin);
    const std::vector<float> weights = values(static_cast<std::size_t>(cout) * cin * 9);
    const std::vector<float> bias = values(cout);
    const std::vector<float> residual = values(static_cast<std::size_t>(n) * h * w * cout);
    Conv3x3<float> conv(cin, cout, h, w, tile);
    conv.set_weights(weights);
    std::vector<float> plain(residual.size()), fused(residual.size());
    conv.forward(x.data(), n, plain.data());
    conv.forward(x.data(), n, fused.data(), ConvEpilogue{bias.data(), residual.data(), true});
    int rectified = 0;
    for (std::size_t i = 0; i < fused.size(); ++i) {
      const float sum = plain[i] + bias[i % cout] + residual[i];
      ASSERT_NEAR(fused[i], std::max(sum, 0.0f), 1e-5f) << "tile " << tile << " at " << i;
      rectified += sum < 0;
    }
    EXPECT_GT(rectified, 0);  // the ReLU had something to do
  }
}

TEST(Winograd, AnInputShorterThanTheLayerIsReportedUnderAddressSanitizer) {
#if defined(__SANITIZE_ADDRESS__)
  // A 9x9 layer of 2 channels reads 162 values a sample; the input holds
  // 161 (a plain vector: Buffer rounds its allocations up to 64 bytes).
  Conv3x3<float> conv(2, 2, 9, 9);
  conv.set_weights(std::vector<float>(2 * 2 * 9, 0.5f));
  const std::vector<float> x(161);
  std::vector<float> y(162);
  EXPECT_DEATH(conv.forward(x.data(), 1, y.data()), "heap-buffer-overflow");
#else
  GTEST_SKIP() << "needs the AddressSanitizer build";
#endif
}

}  // namespace
}  // namespace arbor::nn
