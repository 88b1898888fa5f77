#include "core/cspace/raster.h"

#include <gtest/gtest.h>

using namespace lcnp;

namespace {

std::vector<Move> loopMoves(const std::vector<Vec2>& pts) {
  std::vector<Move> m;
  for (size_t i = 0; i < pts.size(); ++i) m.push_back({pts[i], pts[(i + 1) % pts.size()] - pts[i]});
  return m;
}

int count(const std::vector<uint8_t>& s) {
  int n = 0;
  for (uint8_t v : s) n += v != 0;
  return n;
}

}  // namespace

// Workspace [0, 10]² with 10 × 10 cells: cell coordinates equal world coordinates.
const GridSpec kSpec{10, 10, 1, {0, 0, 10, 10}};

TEST(Raster, SquareMarksTouchedAndInteriorCells) {
  SliceRaster r(kSpec);
  std::vector<uint8_t> s(100, 0);
  r.fillRegion(s.data(), {0, 9, 0, 9}, loopMoves({{2.5, 2.5}, {6.5, 2.5}, {6.5, 5.5}, {2.5, 5.5}}));
  EXPECT_EQ(count(s), 5 * 4);  // cells 2..6 × 2..5
  EXPECT_TRUE(s[3 * 10 + 4]);
  EXPECT_FALSE(s[6 * 10 + 4]);
  // Edges on cell sides touch the cells on both sides (closed squares).
  std::vector<uint8_t> t(100, 0);
  r.fillRegion(t.data(), {0, 9, 0, 9}, loopMoves({{2, 2}, {5, 2}, {5, 4}, {2, 4}}));
  EXPECT_EQ(count(t), 5 * 4);  // cells 1..5 × 1..4
  EXPECT_TRUE(t[1 * 10 + 1]);
  EXPECT_TRUE(t[4 * 10 + 5]);
}

TEST(Raster, NonZeroWindingFillsClockwiseLoopsAndCancelsOpposites) {
  SliceRaster r(kSpec);
  std::vector<uint8_t> cw(100, 0);
  r.fillRegion(cw.data(), {0, 9, 0, 9}, loopMoves({{1.5, 1.5}, {1.5, 8.5}, {8.5, 8.5}, {8.5, 1.5}}));
  EXPECT_EQ(count(cw), 64);
  // A loop and its reverse: winding 0 inside, only the edges' cells are marked.
  std::vector<Move> both = loopMoves({{1.5, 1.5}, {8.5, 1.5}, {8.5, 8.5}, {1.5, 8.5}});
  std::vector<Move> rev = loopMoves({{1.5, 1.5}, {1.5, 8.5}, {8.5, 8.5}, {8.5, 1.5}});
  both.insert(both.end(), rev.begin(), rev.end());
  std::vector<uint8_t> z(100, 0);
  r.fillRegion(z.data(), {0, 9, 0, 9}, both);
  EXPECT_EQ(count(z), 64 - 36);
  EXPECT_FALSE(z[4 * 10 + 4]);
}

TEST(Raster, NearlyHorizontalEdgeOnACellSideTouchesBothRows) {
  SliceRaster r(kSpec);
  std::vector<uint8_t> s(100, 0);
  r.markTouched(s.data(), {0, 9, 0, 9}, {{{1.2, 5 + 1e-13}, {8.7, 5 - 1e-13}}});
  for (int i = 1; i <= 8; ++i) {
    EXPECT_TRUE(s[4 * 10 + i]) << i;
    EXPECT_TRUE(s[5 * 10 + i]) << i;
  }
  EXPECT_EQ(count(s), 16);
}

TEST(Raster, VertexOnARowCentreIsCountedOnce) {
  // A diamond whose side vertices lie exactly on the centre line of row 4, given as moves whose
  // shared endpoints differ in the last bits (as sums computed in different orders do).
  SliceRaster r(kSpec);
  const double e = 1e-15;
  std::vector<Move> m{{{5, 1}, {3.5, 3.5}}, {{8.5, 4.5 + e}, {-3.5, 3.5}}, {{5, 8}, {-3.5, -3.5 - e}}, {{1.5, 4.5 - e}, {3.5, -3.5}}};
  std::vector<uint8_t> s(100, 0);
  r.fillRegion(s.data(), {0, 9, 0, 9}, m);
  EXPECT_TRUE(s[4 * 10 + 5]);
  EXPECT_FALSE(s[4 * 10 + 0]);
  EXPECT_FALSE(s[4 * 10 + 9]);
  EXPECT_FALSE(s[8 * 10 + 9]);
}

TEST(Raster, CellRanges) {
  SliceRaster r(kSpec);
  CellRange in = r.cellsInside({1.5, 2.0, 7.0, 9.99});
  EXPECT_EQ(in.i0, 2);
  EXPECT_EQ(in.i1, 6);
  EXPECT_EQ(in.j0, 2);
  EXPECT_EQ(in.j1, 8);
  CellRange t = r.cellsTouching({1.5, 2.0, 7.0, 20});
  EXPECT_EQ(t.i0, 1);
  EXPECT_EQ(t.i1, 7);
  EXPECT_EQ(t.j0, 1);
  EXPECT_EQ(t.j1, 9);
  EXPECT_TRUE(r.cellsTouching({11, 0, 12, 1}).empty());
  std::vector<uint8_t> s(100, 0);
  r.markOutside(s.data(), in);
  EXPECT_EQ(count(s), 100 - 5 * 7);
}
