#include "games/symmetry.h"

#include "core/check.h"

namespace arbor {

int dihedral_inverse(int sym) {
  // Found by search: cheap, and obviously right for every element.
  constexpr int n = 3;
  for (int t = 0; t < kDihedralCount; ++t) {
    bool identity = true;
    for (int r = 0; r < n && identity; ++r)
      for (int c = 0; c < n && identity; ++c) {
        auto [r1, c1] = dihedral_point(sym, r, c, n);
        auto [r2, c2] = dihedral_point(t, r1, c1, n);
        identity = (r2 == r && c2 == c);
      }
    if (identity) return t;
  }
  ARBOR_CHECK(false);
}

void transform_planes(const PlaneShape& shape, int sym, std::span<const float> in,
                      std::span<float> out) {
  ARBOR_CHECK_EQ(shape.height, shape.width);
  ARBOR_CHECK_EQ(static_cast<int>(in.size()), shape.size());
  ARBOR_CHECK_EQ(static_cast<int>(out.size()), shape.size());
  const int n = shape.height;
  for (int p = 0; p < shape.planes; ++p) {
    const float* src = in.data() + p * n * n;
    float* dst = out.data() + p * n * n;
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c) {
        auto [r2, c2] = dihedral_point(sym, r, c, n);
        dst[r2 * n + c2] = src[r * n + c];
      }
  }
}

}  // namespace arbor
