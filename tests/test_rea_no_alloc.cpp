// The REA's integration loop must not touch the heap: a fixed-step RK4 rollout allocates its
// outputs and workspaces once, however many steps it takes. Allocations are counted by
// support/count_allocations.hpp (not built under ASan).
#include <gtest/gtest.h>

#include "rea/rea/rollout.hpp"
#include "support/count_allocations.hpp"
#include "support/standing_rea.hpp"

namespace {

long allocationsOfRollout(const rea::test::Standing& s, int frames, int substeps) {
  const Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(frames, 0.0, 0.01 * (frames - 1));
  const long before = rea::test::g_allocations.load();
  const rea::rea::Rollout r = rea::rea::rolloutRk4(s.cl, s.point, times, substeps);
  const long count = rea::test::g_allocations.load() - before;
  EXPECT_EQ(r.q.rows(), frames);
  EXPECT_LT(r.max_residual_moment, 1e-9);
  return count;
}

TEST(ReaNoAlloc, Rk4RolloutAllocatesTheSameForAnyNumberOfSteps) {
  const rea::test::Standing s;
  const long short_run = allocationsOfRollout(s, 11, 2);   // 20 steps, 80 stages
  const long long_run = allocationsOfRollout(s, 61, 4);    // 240 steps, 960 stages
  std::cout << "rolloutRk4 allocations: " << short_run << " (80 stages), " << long_run
            << " (960 stages)\n";
  EXPECT_GT(short_run, 0);  // the counter sees the rollout's own outputs
  EXPECT_EQ(long_run, short_run);
}

}  // namespace
