// bench_polygon: is a simple polygon of n vertices simple? Our O(n log n) sweep (loopProblem) against
// CGAL's is_simple_2 (the peer, also a sweep), with the O(n²) all-pairs check this project used
// before (tests/geom/polygon_brute_force.h) as the "before" figure. Median of 3 runs each; the
// all-pairs check runs once (it takes seconds to minutes) and only up to --brute-max vertices.
// Usage: bench_polygon [--brute-max N]   (default 100000)
#include "core/geom/polygon.h"
#include "tests/geom/polygon_brute_force.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <random>

using namespace lcnp;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;

namespace {

double ms(const std::function<void()>& f) {
  auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

double median3(const std::function<void()>& f) {
  double t[3] = {ms(f), ms(f), ms(f)};
  std::sort(t, t + 3);
  return t[1];
}

} // namespace

int main(int argc, char** argv) {
  size_t brute_max = 100000;
  for (int i = 1; i + 1 < argc; ++i)
    if (!std::strcmp(argv[i], "--brute-max")) brute_max = size_t(std::atol(argv[i + 1]));
  std::mt19937_64 rng(2026);
  std::printf("%10s %12s %12s %10s %16s\n", "vertices", "sweep ms", "CGAL ms", "ratio", "all-pairs ms");
  double ours = 0, peer = 0;
  for (size_t n : {10000u, 50000u, 100000u}) {
    const Loop l = brute::starPolygon(n, rng);
    std::vector<K::Point_2> pts;
    for (Vec2 v : l) pts.emplace_back(v.x, v.y);
    bool ok = true, cgal_ok = true;
    const double a = median3([&] { ok = !loopProblem(l); });
    const double b = median3([&] { cgal_ok = CGAL::is_simple_2(pts.begin(), pts.end(), K()); });
    if (!ok || !cgal_ok) {
      std::fprintf(stderr, "bench_polygon: the star of %zu vertices was judged not simple\n", n);
      return 1;
    }
    double c = -1;
    if (n <= brute_max) c = ms([&] { ok = !brute::loopProblem(l); });
    std::printf("%10zu %12.2f %12.2f %10.2f %16s\n", n, a, b, a / b, c < 0 ? "-" : std::to_string(int64_t(c)).c_str());
    ours = a;
    peer = b;
  }
  std::printf("{\"bench\": \"polygon_simple_100k\", \"unit\": \"ms\", \"ours\": %.3f, \"peer\": %.3f, \"ratio\": %.3f}\n", ours,
              peer, ours / peer);
  return 0;
}
