// The growing horizon's stages (horizonStages): doubling from 0.25 s, a stage shorter than the
// fewest frames a solve needs left out, a stage within 25 % of the window merged into the last;
// every list grows strictly and ends with the whole window; start_s 0 is the whole window at once.
#include <gtest/gtest.h>

#include <vector>

#include "rea/elim/problem.hpp"
#include "rea/elim/run.hpp"

namespace {

using rea::elim::horizonStages;
using rea::elim::SolveOptions;

Eigen::VectorXd framesOver(double seconds, double rate) {
  const int n = int(seconds * rate + 0.5) + 1;
  Eigen::VectorXd t(n);
  for (int i = 0; i < n; ++i) t[i] = i / rate;  // as a trial's frame / rate
  return t;
}

TEST(ReaHorizon, DoublesFromAQuarterSecondAndMergesTheLastQuarter) {
  const SolveOptions o;
  // 3 s at 100 Hz: 0.25, 0.5, 1.0, 2.0 s, then all (4.0 s is beyond 75 % of the window).
  EXPECT_EQ(horizonStages(framesOver(3.0, 100.0), o), (std::vector<int>{26, 51, 101, 201, 301}));
  // A walking cycle, 1.22 s at 60 Hz: 0.25 s is 16 frames, too few; 1.0 s is within the last 25 %.
  EXPECT_EQ(horizonStages(framesOver(1.22, 60.0), o), (std::vector<int>{31, 74}));
  // The stair window, 1.59 s at 100 Hz: 1.0 s is not within its last 25 %.
  EXPECT_EQ(horizonStages(framesOver(1.59, 100.0), o), (std::vector<int>{26, 51, 101, 160}));
}

TEST(ReaHorizon, StagesGrowStrictlyFromASolvableLengthToTheWholeWindow) {
  SolveOptions o;
  for (double g : {1.05, 1.25, 2.0, 4.0})
    for (double seconds : {0.25, 0.8, 2.0, 5.0, 9.0}) {
      o.horizon_growth = g;
      const Eigen::VectorXd t = framesOver(seconds, 100.0);
      const std::vector<int> s = horizonStages(t, o);
      ASSERT_FALSE(s.empty());
      EXPECT_EQ(s.back(), int(t.size()));
      for (size_t k = 0; k + 1 < s.size(); ++k) {
        EXPECT_GE(s[k], rea::elim::kMinWindowFrames);
        EXPECT_LT(s[k], s[k + 1]);
        EXPECT_LT(t[s[k] - 1], 0.75 * t[t.size() - 1]) << "a stage within 25 % of the window is merged";
      }
    }
  o.horizon_start_s = 0.0;
  EXPECT_EQ(horizonStages(framesOver(3.0, 100.0), o), std::vector<int>{301});
}

}  // namespace
