// The algorithms run inside the REA's integration loop: once Data is sized, no call may touch
// the heap. Allocations are counted by support/count_allocations.hpp, for double and Jet
// scalars.
#include <gtest/gtest.h>

#include "rea/dynamics/algorithms.hpp"
#include "rea/model/urdf_loader.hpp"
#include "support/count_allocations.hpp"
#include "support/random_urdf.hpp"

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
  const long before = rea::test::g_allocations.load();
  rea::dynamics::massMatrixAndBias(model, params, data, q, qd, g);
  rea::dynamics::crba(model, params, data, q);
  rea::dynamics::bias(model, params, data, q, qd, g);
  rea::dynamics::rootRows(model, params, data, q, qd, g, ext);
  rea::dynamics::inverseDynamics(model, params, data, q, qd, qd, g, ext);
  rea::dynamics::forwardKinematics(model, params, data, q);
  rea::dynamics::pointPosition(data, model.nv() - 1, rea::Vec3<S>(S(0.1), S(0.2), S(0.3)));
  return rea::test::g_allocations.load() - before;
}

TEST(NoAllocation, DoubleAlgorithmsDoNotAllocate) { EXPECT_EQ(allocationsOfOneStep<double>(), 0); }
TEST(NoAllocation, Jet8AlgorithmsDoNotAllocate) { EXPECT_EQ(allocationsOfOneStep<rea::dynamics::Jet8>(), 0); }
TEST(NoAllocation, CounterSeesAllocations) {
  const long before = rea::test::g_allocations.load();
  void* volatile p = ::operator new(64);  // a direct call, which the compiler may not elide
  ::operator delete(p);
  rea::VecX<double> v(100);  // an Eigen heap allocation is counted too
  v.setZero();
  EXPECT_EQ(rea::test::g_allocations.load() - before, 2);
}

}  // namespace
