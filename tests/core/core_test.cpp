#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "core/check.h"
#include "core/fixed_vector.h"
#include "core/rng.h"
#include "core/sha256.h"

namespace arbor {
namespace {

TEST(Check, FailurePrintsBothOperands) {
  const int seven = 7;
  EXPECT_DEATH(ARBOR_CHECK_EQ(seven, 8), "seven == 8 \\(7 vs 8\\)");
  EXPECT_DEATH(ARBOR_CHECK(seven < 0), "check failed: seven < 0");
}

TEST(Check, DcheckFollowsTheBuildType) {
#ifdef NDEBUG
  ARBOR_DCHECK_EQ(1, 2);  // compiled out
#else
  EXPECT_DEATH(ARBOR_DCHECK_EQ(1, 2), "1 == 2");
#endif
}

TEST(Rng, SameSeedSameSequence) {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next();
    EXPECT_EQ(x, b.next());
    EXPECT_NE(x, c.next());
  }
  Rng s1("selfplay/worker-1"), s2("selfplay/worker-1"), s3("selfplay/worker-2");
  EXPECT_EQ(s1.next(), s2.next());
  EXPECT_NE(s1.next(), s3.next());
}

TEST(Rng, UniformIsUnbiased) {
  // Chi-square over 10 cells, 100k draws: 9 degrees of freedom, the 0.999
  // quantile is 27.9.
  Rng rng(7);
  std::array<int, 10> counts{};
  constexpr int kDraws = 100000;
  for (int i = 0; i < kDraws; ++i) ++counts[rng.uniform(10)];
  double chi2 = 0;
  for (int c : counts) chi2 += (c - kDraws / 10.0) * (c - kDraws / 10.0) / (kDraws / 10.0);
  EXPECT_LT(chi2, 27.9);
  double sum = 0;
  for (int i = 0; i < kDraws; ++i) {
    const double u = rng.uniform_double();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / kDraws, 0.5, 0.005);  // sd of the mean is 0.0009
}

TEST(FixedVector, PushPopAndIterate) {
  FixedVector<int, 4> v;
  v.push_back(1);
  v.push_back(2);
  v.push_back(3);
  v.pop_back();
  int sum = 0;
  for (int x : v) sum += x;
  EXPECT_EQ(sum, 3);
  EXPECT_EQ(v.size(), 2u);
  EXPECT_EQ(v.back(), 2);
}

}  // namespace
}  // namespace arbor

namespace arbor {
namespace {

// FIPS 180-4 examples, and the one- and two-block padding boundaries.
TEST(Sha256, KnownDigests) {
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

}  // namespace
}  // namespace arbor
