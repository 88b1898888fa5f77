// Our O(n log n) simple-loop test (loopProblem) against CGAL's is_simple_2 on random loops, most on a
// small integer grid (collinear edges, touching vertices, vertices on edges), and on large stars.
#include "core/geom/polygon.h"
#include "tests/geom/polygon_brute_force.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>

#include <gtest/gtest.h>

#include <random>

using namespace lcnp;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;

namespace {
bool cgalSimple(const Loop& l) {
  std::vector<K::Point_2> pts;
  for (Vec2 v : l) pts.emplace_back(v.x, v.y);
  return CGAL::is_simple_2(pts.begin(), pts.end(), K());
}
} // namespace

TEST(SimpleLoopVsCgal, AgreesOnRandomGridLoops) {
  std::mt19937_64 rng(23);
  int simple = 0, compared = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    Loop l;
    const size_t n = 3 + rng() % 8;
    for (size_t i = 0; i < n; ++i) l.push_back({double(rng() % 5), double(rng() % 5)});
    const auto why = loopProblem(l);
    if (why && why->find("zero area") != std::string::npos) continue;  // CGAL has no area rule
    ++compared;
    ASSERT_EQ(!why, cgalSimple(l)) << "trial " << trial << ": " << why.value_or("simple");
    simple += !why;
  }
  EXPECT_GT(compared, 15000);
  EXPECT_GT(simple, 500);
}

TEST(SimpleLoopVsCgal, AgreesOnLargeStarsAndTheirCrossedVariants) {
  std::mt19937_64 rng(29);
  for (size_t n : {1000u, 20000u}) {
    Loop l = brute::starPolygon(n, rng);
    EXPECT_TRUE(!loopProblem(l) && cgalSimple(l));
    std::swap(l[5], l[n / 3]);
    EXPECT_TRUE(loopProblem(l) && !cgalSimple(l));
  }
}
