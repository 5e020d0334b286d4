// The rollout policy's move features on hand-set boards, and the 3x3
// pattern classes against Burnside's count.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "games/go/move_features.h"

namespace arbor::go {
namespace {
namespace mf = move_feature;

std::vector<int> features_of(const Board& b, Color me, Point last, Point p) {
  MoveFeatures f;
  f.prepare(b, me, last);
  std::array<int, mf::kMaxActive> ids;
  const int n = f.features(p, ids);
  return {ids.begin(), ids.begin() + n};
}

bool has(const std::vector<int>& ids, int feature) {
  return std::find(ids.begin(), ids.end(), feature) != ids.end();
}

// The dihedral group of the square acting on the 8-point ring gives, by
// Burnside's lemma, (4^8 + 2 * 4^2 + 4^4 + 4 * 4^5) / 8 = 8740 classes of
// 4-colour rings; every code maps into its own class.
TEST(MoveFeatures, PatternClassesAreTheSymmetryClasses) {
  std::set<int> classes;
  for (int code = 0; code < mf::kPatterns; ++code) {
    const int c = MoveFeatures::canonical_pattern(code);
    ASSERT_LE(c, code);
    ASSERT_EQ(MoveFeatures::canonical_pattern(c), c);
    classes.insert(c);
  }
  EXPECT_EQ(classes.size(), 8740u);
  // A quarter turn (two places on the ring) and a mirror keep the class.
  const int code = 0b11'10'01'00'00'01'10'11;
  const int turned = ((code << 4) | (code >> 12)) & 0xFFFF;
  EXPECT_EQ(MoveFeatures::canonical_pattern(code), MoveFeatures::canonical_pattern(turned));
}

TEST(MoveFeatures, CornerPatternSeesTheWalls) {
  Board b(5);
  b.play(b.point(0, 1), kWhite);
  b.play(b.point(1, 0), kBlack);
  MoveFeatures f;
  f.prepare(b, kBlack, kNoPoint);
  // N, NE, E, SE, S, SW, W, NW of (0,0): wall, wall, White, empty, Black,
  // wall, wall, wall; for Black: 3 3 2 0 1 3 3 3.
  const int digits[8] = {3, 3, 2, 0, 1, 3, 3, 3};
  int expected = 0;
  for (int i = 0; i < 8; ++i) expected |= digits[i] << (2 * i);
  EXPECT_EQ(f.pattern_code(b.point(0, 0)), expected);
  // For White the stones swap sides.
  f.prepare(b, kWhite, kNoPoint);
  EXPECT_EQ(f.pattern_code(b.point(0, 0)), expected ^ (3 << 4) ^ (3 << 8));
}

TEST(MoveFeatures, CapturesEscapesSelfAtariAndAtari) {
  Board b(5);
  // White (2,2) surrounded on three sides: its liberty is (2,3).
  b.play(b.point(2, 2), kWhite);
  b.play(b.point(1, 2), kBlack);
  b.play(b.point(2, 1), kBlack);
  b.play(b.point(3, 2), kBlack);
  const Point liberty = b.point(2, 3);
  const auto black = features_of(b, kBlack, kNoPoint, liberty);
  EXPECT_TRUE(has(black, mf::kCaptureOne));
  EXPECT_FALSE(has(black, mf::kSelfAtari));
  const auto white = features_of(b, kWhite, kNoPoint, liberty);
  EXPECT_TRUE(has(white, mf::kEscapeAtari));
  EXPECT_FALSE(has(white, mf::kCaptureOne));

  Board c(5);
  c.play(c.point(1, 0), kWhite);
  c.play(c.point(1, 1), kBlack);
  // Black in the corner would have one liberty left, at (0,1).
  EXPECT_TRUE(has(features_of(c, kBlack, kNoPoint, c.point(0, 0)), mf::kSelfAtari));
  EXPECT_FALSE(has(features_of(c, kBlack, kNoPoint, c.point(2, 2)), mf::kSelfAtari));
  // White (1,0) has two liberties, (0,0) and (2,0); Black at (2,0) leaves one.
  EXPECT_TRUE(has(features_of(c, kBlack, kNoPoint, c.point(2, 0)), mf::kAtari));
  EXPECT_FALSE(has(features_of(c, kBlack, kNoPoint, c.point(3, 3)), mf::kAtari));

  // Two white stones in atari are a bigger capture.
  Board d(5);
  d.play(d.point(0, 0), kWhite);
  d.play(d.point(0, 1), kWhite);
  d.play(d.point(1, 0), kBlack);
  d.play(d.point(1, 1), kBlack);
  EXPECT_TRUE(has(features_of(d, kBlack, kNoPoint, d.point(0, 2)), mf::kCaptureFew));
}

TEST(MoveFeatures, DistanceToTheLastMove) {
  Board b(9);
  const Point last = b.point(4, 4);
  b.play(last, kWhite);
  const auto at = [&](int r, int c) { return features_of(b, kBlack, last, b.point(r, c)); };
  EXPECT_TRUE(has(at(3, 3), mf::kNearLast));      // diagonal: touching
  EXPECT_TRUE(has(at(4, 5), mf::kNearLast));      // beside it
  EXPECT_TRUE(has(at(4, 6), mf::kNearLast + 1));  // Manhattan 2
  EXPECT_TRUE(has(at(2, 5), mf::kNearLast + 2));  // 3
  EXPECT_TRUE(has(at(6, 6), mf::kNearLast + 3));  // 4
  EXPECT_TRUE(has(at(0, 0), mf::kFarFromLast));   // 8
  const auto none = features_of(b, kBlack, kNoPoint, b.point(0, 0));
  for (int k = mf::kNearLast; k <= mf::kFarFromLast; ++k) EXPECT_FALSE(has(none, k));
}

}  // namespace
}  // namespace arbor::go
