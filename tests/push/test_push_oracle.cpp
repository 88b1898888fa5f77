// The simulator against the independent minimum-power oracle (shared/oracles/push): random pushes of
// random polygons, point and round pushers, hull and explicit supports; every compared case must end
// within 0.1 mm and 0.1° with the same contact, mode and slip-off.
#include "tests/push/oracle_client.h"
#include "tests/push/random_cases.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

using namespace lcnp;
using namespace lcnp::test;

namespace {

nlohmann::json requestOf(const RandomCase& c) {
  nlohmann::json r;
  nlohmann::json poly = nlohmann::json::array();
  for (Vec2 v : c.outline) poly.push_back({v.x, v.y});
  r["polygon"] = poly;
  r["pose"] = {c.pose.x, c.pose.y, c.pose.theta};
  if (c.hull) {
    r["support"] = "hull";
  } else {
    nlohmann::json pts = nlohmann::json::array();
    for (Vec2 p : c.support.points) pts.push_back({p.x, p.y});
    r["support"] = {{"points", pts}, {"weights", c.support.weights}};
  }
  r["mu_c"] = c.mu_c;
  r["mu_s"] = 0.5;
  r["pusher_radius"] = c.radius;
  r["pusher_start"] = {c.action.start.x, c.action.start.y};
  r["pusher_delta"] = {c.action.delta.x, c.action.delta.y};
  r["step"] = 5e-4;
  return r;
}

// Cases outside what both models claim: a disc wedged at a reflex corner (the oracle's own
// approximation) and anything the oracle itself flags.
bool excluded(const nlohmann::json& a) {
  if (a.contains("error")) return true;
  for (const auto& w : a["warnings"]) {
    const std::string s = w.get<std::string>();
    if (s.find("clockwise") == std::string::npos) return true;
  }
  for (const auto& e : a["events"]) {
    if (e.contains("where") && e["where"][0] == "apex") return true;
  }
  if (a.contains("contact_feature_end") && a["contact_feature_end"][0] == "apex") return true;
  return false;
}

// The oracle's mode with phases shorter than 1e-9 m left out (the simulator's rule: a touch of the
// cone edge at one instant does not make a push "mixed").
std::string oracleMode(const nlohmann::json& a, double push_length) {
  const std::string mode = a["mode"].get<std::string>();
  if (mode != "mixed") return mode;
  std::vector<std::pair<double, std::string>> sw;
  double start = -1;
  for (const auto& e : a["events"]) {
    const std::string ev = e["event"].get<std::string>();
    if (ev == "contact" && start < 0) start = e["s"].get<double>();
    if (ev == "stick" || ev == "slide") sw.push_back({e["s"].get<double>(), ev});
  }
  double end = push_length;
  for (const auto& e : a["events"]) {
    const std::string ev = e["event"].get<std::string>();
    if ((ev == "slip_off" || ev == "separate") && !sw.empty() && e["s"].get<double>() >= sw.back().first) {
      end = e["s"].get<double>();
      break;
    }
  }
  double stick = 0, slide = 0;
  std::string cur = sw.front().second == "stick" ? "slide" : "stick";
  double from = start;
  for (const auto& [s, m] : sw) {
    (cur == "stick" ? stick : slide) += s - from;
    cur = m;
    from = s;
  }
  (cur == "stick" ? stick : slide) += end - from;
  const bool st = stick > 1e-9, sl = slide > 1e-9;
  return st && sl ? "mixed" : (st ? "stick" : (sl ? "slide" : mode));
}

bool wedgeEvent(const nlohmann::json& a, double radius) {
  if (radius <= 0) return false;
  for (const auto& e : a["events"])
    if (e["event"] == "vertex") return true;  // disc entered a reflex apex
  return false;
}

} // namespace

TEST(PushOracle, RandomPushesAgreeWithMinimumPowerOracle) {
  const std::string why = pythonMissing();
  if (!why.empty()) GTEST_SKIP() << why;
  ASSERT_TRUE(oracleFound()) << "push oracle not found at " << oraclePath();
  std::mt19937_64 rng(20240601);
  std::vector<RandomCase> cases;
  nlohmann::json reqs = nlohmann::json::array();
  const int kCases = 540;
  for (int i = 0; i < kCases; ++i) {
    cases.push_back(randomCase(rng, i % 4));
    reqs.push_back(requestOf(cases.back()));
  }
  const nlohmann::json ans = runOracle(reqs);
  ASSERT_EQ(ans.size(), cases.size());
  int compared = 0, n_slide = 0, n_stick = 0, n_mixed = 0, n_slip = 0, n_corner = 0, n_disc = 0, n_none = 0;
  std::vector<double> dpos, dang;
  for (size_t i = 0; i < cases.size(); ++i) {
    const nlohmann::json& a = ans[i];
    if (excluded(a) || wedgeEvent(a, cases[i].radius)) continue;
    const RandomCase& c = cases[i];
    const PushModel m = makePushModel(c.outline, c.support, c.mu_c, c.radius);
    FreePushOptions opt;  // the default 0.5 mm step
    const FreePushResult r = pushFree(m, c.pose, c.action, opt);
    ++compared;
    const Pose2 p = r.result.after;
    const double ex = p.x - a["pose_after"][0].get<double>(), ey = p.y - a["pose_after"][1].get<double>();
    const double eth = wrapPi(p.theta - a["pose_after"][2].get<double>());
    dpos.push_back(std::hypot(ex, ey));
    dang.push_back(std::abs(radToDeg(eth)));
    const std::string mode = oracleMode(a, norm(c.action.delta));
    n_stick += mode == "stick", n_slide += mode == "slide", n_mixed += mode == "mixed", n_none += mode == "none";
    n_slip += a["slipped_off"].get<bool>();
    n_corner += a["corner_turns"].get<int>() > 0;
    n_disc += c.radius > 0;
    EXPECT_LT(dpos.back(), 1e-4) << "case " << i << " " << reqs[i].dump();
    EXPECT_LT(dang.back(), 0.1) << "case " << i << " " << reqs[i].dump();
    EXPECT_EQ(contactModeName(r.result.mode), mode) << "case " << i << " " << reqs[i].dump();
    EXPECT_EQ(r.result.slipped_off, a["slipped_off"].get<bool>()) << "case " << i << " " << reqs[i].dump();
    EXPECT_EQ(r.result.contact, a["contact"].get<bool>()) << "case " << i;
  }
  std::sort(dpos.begin(), dpos.end());
  std::sort(dang.begin(), dang.end());
  ASSERT_FALSE(dpos.empty());
  std::printf("oracle agreement over %d cases (%d disc): position max %.3g mm median %.3g mm; angle max %.3g deg "
              "median %.3g deg; modes stick %d slide %d mixed %d none %d; slip-offs %d; corner turns %d\n",
              compared, n_disc, 1e3 * dpos.back(), 1e3 * dpos[dpos.size() / 2], dang.back(), dang[dang.size() / 2],
              n_stick, n_slide, n_mixed, n_none, n_slip, n_corner);
  EXPECT_GE(compared, 500);
  EXPECT_GT(n_slip, 20);
  EXPECT_GT(n_stick, 20);
  EXPECT_GT(n_slide, 20);
  EXPECT_GT(n_mixed, 10);
  EXPECT_GT(n_corner, 5);
}
