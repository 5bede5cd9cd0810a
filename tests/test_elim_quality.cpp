// The projection that stops a solve which cannot beat the cost to beat ("both" strategies):
// a geometric fall is projected exactly, so it is never stopped while its limit is below the
// bar, and is stopped once the bar is out of reach; a fall that is not slowing down, or a cost
// already at or below the bar, never is; a stalled one above the bar is.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "rea/elim/quality.hpp"

namespace {

using rea::elim::projectedToEndAbove;

/// c_k = limit + a q^k, k = 0..count-1.
std::vector<double> geometric(double limit, double a, double q, int count) {
  std::vector<double> c;
  for (int k = 0; k < count; ++k) c.push_back(limit + a * std::pow(q, k));
  return c;
}

TEST(ReaQuality, AGeometricFallIsNeverStoppedWhileItsLimitIsBelowTheBar) {
  for (double q : {0.3, 0.7, 0.9, 0.97})
    for (double bar : {1.0, 1.01, 1.5, 3.0})
      for (int n = 1; n <= 200; ++n)
        EXPECT_FALSE(projectedToEndAbove(geometric(0.99, 5.0, q, n), bar)) << "q " << q << " bar " << bar << " n " << n;
}

TEST(ReaQuality, AGeometricFallIsStoppedOnceTheBarIsOutOfReach) {
  for (double q : {0.3, 0.7, 0.9}) {
    // After iteration k, what is left is a q^k (exact for a geometric fall), so the
    // projection limit + a q^k - 3 a q^k exceeds the bar from the first k with
    // 2 a q^k < limit - bar, and not before two spans of four iterations are there.
    const double limit = 1.0, a = 5.0, bar = 0.9;
    int expected = 9;
    while (2.0 * a * std::pow(q, expected - 1) >= limit - bar) ++expected;
    int stopped_at = -1;
    for (int n = 1; n <= 300 && stopped_at < 0; ++n)
      if (projectedToEndAbove(geometric(limit, a, q, n), bar)) stopped_at = n;
    EXPECT_EQ(stopped_at, expected) << q;
  }
}

TEST(ReaQuality, NoStopWithoutABarAtTheBarOrWhileTheFallSpeedsUp) {
  const std::vector<double> falling = geometric(1.0, 5.0, 0.8, 40);
  EXPECT_FALSE(projectedToEndAbove(falling, std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(projectedToEndAbove(falling, falling.back()));  // at the bar: not above it
  std::vector<double> speeding;
  for (int k = 0; k < 20; ++k) speeding.push_back(10.0 - 0.01 * k * k);  // falls faster each time
  EXPECT_FALSE(projectedToEndAbove(speeding, 1.0));
  const std::vector<double> stalled(20, 2.0);
  EXPECT_TRUE(projectedToEndAbove(stalled, 1.0));
  EXPECT_FALSE(projectedToEndAbove(stalled, 2.0));
}

}  // namespace
