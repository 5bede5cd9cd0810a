// The algorithms run inside the REA's integration loop: once Data is sized, no call may touch
// the heap. malloc itself is counted (Eigen allocates with malloc, operator new ends in malloc
// too), for double and Jet scalars. glibc's __libc_* entry points do the real work.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>

#include "rea/dynamics/algorithms.hpp"
#include "rea/model/urdf_loader.hpp"
#include "support/random_urdf.hpp"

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

template <class S>
long allocationsOfOneStep() {
  rea::test::RandomTreeOptions o;
  o.six_dof_root = true;
  o.seed = 3;
  const rea::model::Model model = rea::model::loadUrdfString(rea::test::randomTreeUrdf(o));
  const rea::model::Parameters<S> params = model.parameters.template cast<S>();
  rea::dynamics::Data<S> data(model);
  const rea::VecX<S> q = rea::VecX<S>::Constant(model.nv(), S(0.3));
  const rea::VecX<S> qd = rea::VecX<S>::Constant(model.nv(), S(-0.2));
  std::vector<rea::dynamics::ExternalWrench<S>> ext(2);
  ext[0].body = model.nv() - 1;
  ext[1].body = 6;
  const rea::Vec3<double> g(0, -9.81, 0);
  const long before = g_allocations.load();
  rea::dynamics::massMatrixAndBias(model, params, data, q, qd, g);
  rea::dynamics::crba(model, params, data, q);
  rea::dynamics::bias(model, params, data, q, qd, g);
  rea::dynamics::rootRows(model, params, data, q, qd, g, ext);
  rea::dynamics::inverseDynamics(model, params, data, q, qd, qd, g, ext);
  rea::dynamics::forwardKinematics(model, params, data, q);
  rea::dynamics::pointPosition(data, model.nv() - 1, rea::Vec3<S>(S(0.1), S(0.2), S(0.3)));
  return g_allocations.load() - before;
}

TEST(NoAllocation, DoubleAlgorithmsDoNotAllocate) { EXPECT_EQ(allocationsOfOneStep<double>(), 0); }
TEST(NoAllocation, Jet8AlgorithmsDoNotAllocate) {
  EXPECT_EQ(allocationsOfOneStep<rea::dynamics::Jet8>(), 0);
}
TEST(NoAllocation, CounterSeesAllocations) {
  const long before = g_allocations.load();
  void* volatile p = ::operator new(64);  // a direct call, which the compiler may not elide
  ::operator delete(p);
  rea::VecX<double> v(100);  // an Eigen heap allocation is counted too
  v.setZero();
  EXPECT_EQ(g_allocations.load() - before, 2);
}

}  // namespace
