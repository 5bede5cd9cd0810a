// The REA's integration loop must not touch the heap: a fixed-step RK4 rollout allocates its
// outputs and workspaces once, however many steps it takes. Allocations are counted by
// support/count_allocations.hpp (not built under ASan).
#include <gtest/gtest.h>

#include "rea/elim/layout.hpp"
#include "rea/elim/rollout.hpp"
#include "support/count_allocations.hpp"
#include "support/standing_rea.hpp"

namespace {

long allocationsOfRollout(const rea::test::Standing& s, int frames, int substeps) {
  const Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(frames, 0.0, 0.01 * (frames - 1));
  const long before = rea::test::g_allocations.load();
  const rea::elim::Rollout r = rea::elim::rolloutRk4(s.cl, s.point, times, substeps);
  const long count = rea::test::g_allocations.load() - before;
  EXPECT_EQ(r.q.rows(), frames);
  EXPECT_LT(r.max_residual_moment, 1e-9);
  return count;
}

TEST(ReaNoAlloc, Rk4RolloutAllocatesTheSameForAnyNumberOfSteps) {
  const rea::test::Standing s;
  const long short_run = allocationsOfRollout(s, 11, 2);  // 20 steps, 80 stages
  const long long_run = allocationsOfRollout(s, 61, 4);   // 240 steps, 960 stages
  std::cout << "rolloutRk4 allocations: " << short_run << " (80 stages), " << long_run << " (960 stages)\n";
  EXPECT_GT(short_run, 0);  // the counter sees the rollout's own outputs
  EXPECT_EQ(long_run, short_run);
}

/// The sensitivity rollout's allocations, one thread, 11 frames.
long allocationsOfSensitivityRollout(const rea::test::Standing& s, int substeps) {
  std::vector<std::string> names;
  for (int i : s.cl.reduction.independent()) names.push_back(s.model.joints[i].name);
  const rea::elim::DesignLayout layout(s.model, s.cl.reduction, rea::elim::ModSwitches::parse("1234"),
                                       rea::elim::paperGainGroups(names), rea::elim::GainOptions{},
                                       rea::elim::Mod4Options{}, s.point);
  const Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(11, 0.0, 0.1);
  rea::elim::IntegratorOptions o;
  o.substeps = substeps;
  o.threads = 1;
  std::vector<Eigen::MatrixXd> Sq;
  const long before = rea::test::g_allocations.load();
  const rea::elim::Rollout r =
      rea::elim::rolloutRk4WithSensitivities(s.cl, layout, layout.initialVector(), times, o, Sq);
  const long count = rea::test::g_allocations.load() - before;
  EXPECT_EQ(int(Sq.size()), 11);
  EXPECT_LT(r.max_residual_moment, 1e-9);
  return count;
}

// The sensitivity rollout keeps each stage's argument and derivatives (q, v, P, C, Fg, Fx,
// Fpi: 7 arrays) for the propagation; computing them (analytic state and placement columns,
// inertial columns, Jets where needed) and propagating S must allocate nothing more, however
// many stages. (Fails with a temporary per stage: it found two.)
TEST(ReaNoAlloc, SensitivityRolloutAllocatesOnlyWhatItStoresPerStage) {
  const rea::test::Standing s;
  const long coarse = allocationsOfSensitivityRollout(s, 2);  // 80 stages
  const long fine = allocationsOfSensitivityRollout(s, 8);    // 320 stages
  std::cout << "rolloutRk4WithSensitivities allocations: " << coarse << " (80 stages), " << fine << " (320 stages)\n";
  EXPECT_GT(coarse, 0);
  EXPECT_EQ(fine - coarse, 7 * (320 - 80));
}

}  // namespace
