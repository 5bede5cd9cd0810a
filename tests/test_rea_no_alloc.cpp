// The REA's integration loop must not touch the heap: a fixed-step RK4 rollout allocates its
// outputs and workspaces once, however many steps it takes. malloc is counted as in
// test_dynamics_no_alloc (glibc's __libc_* entry points do the work; not built under ASan).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>

#include "rea/rea/rollout.hpp"
#include "support/standing_rea.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void* malloc(size_t n) {
  ++g_allocations;
  return __libc_malloc(n);
}
void* calloc(size_t n, size_t size) {
  ++g_allocations;
  return __libc_calloc(n, size);
}
void* realloc(void* p, size_t n) {
  ++g_allocations;
  return __libc_realloc(p, n);
}
}

namespace {

long allocationsOfRollout(const rea::test::Standing& s, int frames, int substeps) {
  const Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(frames, 0.0, 0.01 * (frames - 1));
  const long before = g_allocations.load();
  const rea::rea::Rollout r = rea::rea::rolloutRk4(s.cl, s.point, times, substeps);
  const long count = g_allocations.load() - before;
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
