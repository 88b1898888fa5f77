// The hand-written Dubins words (core/car/dubins.h) against OMPL 1.5's DubinsStateSpace, an
// independent implementation: the shortest length agrees on random pose pairs, and every path we
// return lands on its goal.
#include "core/car/dubins.h"

#include <ompl/base/ScopedState.h>
#include <ompl/base/spaces/DubinsStateSpace.h>

#include <gtest/gtest.h>

#include <random>

using namespace lcnp;
namespace ob = ompl::base;

TEST(DubinsOracle, ShortestLengthMatchesOmplOnRandomPairs) {
  CarParams car;
  const double r = car.minTurnRadius();
  auto space = std::make_shared<ob::DubinsStateSpace>(r);
  ob::RealVectorBounds b(2);
  b.setLow(-30);
  b.setHigh(30);
  space->setBounds(b);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> xy(-12, 12), th(-kPi, kPi);
  int compared = 0;
  for (int i = 0; i < 400; ++i) {
    const Pose2 a{xy(rng), xy(rng), th(rng)}, q{xy(rng), xy(rng), th(rng)};
    ob::ScopedState<ob::SE2StateSpace> sa(space), sb(space);
    sa->setXY(a.x, a.y);
    sa->setYaw(a.theta);
    sb->setXY(q.x, q.y);
    sb->setYaw(q.theta);
    const double ompl_len = space->distance(sa.get(), sb.get());  // metres (OMPL scales by the radius)
    std::vector<DubinsPath> ours = dubinsPaths(car, a, q);
    ASSERT_FALSE(ours.empty()) << "a Dubins path always exists (pair " << i << ")";
    EXPECT_NEAR(ours.front().length, ompl_len, 1e-6 * std::max(1.0, ompl_len)) << "pair " << i << " " << ours.front().word;
    ++compared;
  }
  EXPECT_EQ(compared, 400);
}

TEST(DubinsOracle, BackwardsIsTheForwardPathDrivenInReverse) {
  CarParams car;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> xy(-8, 8), th(-kPi, kPi);
  for (int i = 0; i < 100; ++i) {
    const Pose2 a{xy(rng), xy(rng), th(rng)}, q{xy(rng), xy(rng), th(rng)};
    std::vector<DubinsPath> back = dubinsPaths(car, a, q, true), fwd = dubinsPaths(car, q, a, false);
    ASSERT_FALSE(back.empty());
    EXPECT_NEAR(back.front().length, fwd.front().length, 1e-9);
    for (const DubinsPath& p : back) {
      for (const CarPiece& c : p.pieces) EXPECT_LT(c.action.v, 0) << "backwards all the way";
      const Pose2 end = drivePieces(car, a, {p.pieces.begin(), p.pieces.end()});
      EXPECT_NEAR(end.x, q.x, 1e-6);
      EXPECT_NEAR(end.y, q.y, 1e-6);
      EXPECT_NEAR(wrapPi(end.theta - q.theta), 0.0, 1e-6);
    }
  }
}
