// The Jet path: same values as double, and derivatives — with respect to joint values and to the
// model's own parameters (joint origins, masses, COMs, inertias) — equal to finite differences.
#include <gtest/gtest.h>

#include <random>

#include "rea/dynamics/algorithms.hpp"
#include "rea/model/urdf_loader.hpp"
#include "support/random_urdf.hpp"

namespace {

using rea::MatX;
using rea::Vec3;
using rea::VecX;
using rea::dynamics::Data;
using Jet = rea::dynamics::Jet8;
using rea::model::Model;
using rea::model::Parameters;

const Vec3<double> kGravity(0.0, -9.81, 0.0);

Model randomModel(unsigned seed) {
  rea::test::RandomTreeOptions o;
  o.seed = seed;
  o.six_dof_root = true;
  o.joints = 12;
  return rea::model::loadUrdfString(rea::test::randomTreeUrdf(o), "random");
}

/// Mass matrix, bias and root rows stacked into one vector, for comparisons.
template <class S>
VecX<S> dynamicsOutputs(const Model& model, const Parameters<S>& params, const VecX<S>& q, const VecX<S>& qd) {
  Data<S> d(model);
  rea::dynamics::massMatrixAndBias(model, params, d, q, qd, kGravity);
  const int n = model.nv();
  VecX<S> out(n * n + n + 6 * n + 6);
  out << Eigen::Map<const VecX<S>>(d.M.data(), n * n), d.bias, VecX<S>::Zero(6 * n + 6);
  rea::dynamics::rootRows(model, params, d, q, qd, kGravity, {});
  out.segment(n * n + n, 6 * n) = Eigen::Map<const VecX<S>>(d.root_A.data(), 6 * n);
  out.tail(6) = d.root_b;
  return out;
}

VecX<double> values(const VecX<Jet>& v) {
  VecX<double> out(v.size());
  for (int i = 0; i < v.size(); ++i) out[i] = v[i].a;
  return out;
}

VecX<double> derivative(const VecX<Jet>& v, int k) {
  VecX<double> out(v.size());
  for (int i = 0; i < v.size(); ++i) out[i] = v[i].v[k];
  return out;
}

double relErr(const VecX<double>& a, const VecX<double>& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

class JetPath : public ::testing::TestWithParam<unsigned> {
 protected:
  void SetUp() override {
    model = randomModel(GetParam());
    std::mt19937 rng(GetParam());
    std::normal_distribution<double> nd(0.0, 0.7);
    q.resize(model.nv());
    qd.resize(model.nv());
    for (int i = 0; i < model.nv(); ++i) {
      q[i] = nd(rng);
      qd[i] = nd(rng);
    }
  }
  Model model;
  VecX<double> q, qd;
};

TEST_P(JetPath, ValuesEqualTheDoublePath) {
  const VecX<double> ref = dynamicsOutputs(model, model.parameters, q, qd);
  const VecX<Jet> jet =
      dynamicsOutputs(model, model.parameters.cast<Jet>(), VecX<Jet>(q.cast<Jet>()), VecX<Jet>(qd.cast<Jet>()));
  EXPECT_LT(relErr(values(jet), ref), 1e-14);
  const VecX<rea::dynamics::Jet32> jet32 = dynamicsOutputs(model, model.parameters.cast<rea::dynamics::Jet32>(),
                                                           VecX<rea::dynamics::Jet32>(q.cast<rea::dynamics::Jet32>()),
                                                           VecX<rea::dynamics::Jet32>(qd.cast<rea::dynamics::Jet32>()));
  for (int i = 0; i < ref.size(); ++i) ASSERT_NEAR(jet32[i].a, ref[i], 1e-12 * (1 + std::abs(ref[i])));
}

TEST_P(JetPath, StateDerivativesMatchFiniteDifferences) {
  // Seed 4 joint values and 4 joint velocities spread over the tree.
  const int n = model.nv();
  VecX<Jet> qj = q.cast<Jet>(), qdj = qd.cast<Jet>();
  std::vector<std::pair<bool, int>> seeds;
  for (int k = 0; k < 4; ++k) seeds.push_back({true, (k * (n - 1)) / 3});
  for (int k = 0; k < 4; ++k) seeds.push_back({false, (k * (n - 1)) / 3});
  for (int k = 0; k < 8; ++k) (seeds[k].first ? qj : qdj)[seeds[k].second].v[k] = 1.0;
  const VecX<Jet> out = dynamicsOutputs(model, model.parameters.cast<Jet>(), qj, qdj);
  const double h = 1e-6;
  for (int k = 0; k < 8; ++k) {
    VecX<double> qp = q, qm = q, vp = qd, vm = qd;
    (seeds[k].first ? qp : vp)[seeds[k].second] += h;
    (seeds[k].first ? qm : vm)[seeds[k].second] -= h;
    const VecX<double> fd =
        (dynamicsOutputs(model, model.parameters, qp, vp) - dynamicsOutputs(model, model.parameters, qm, vm)) / (2 * h);
    EXPECT_LT(relErr(derivative(out, k), fd), 1e-6) << "seed " << k;
  }
}

TEST_P(JetPath, ParameterDerivativesMatchFiniteDifferences) {
  // One seed in each kind of parameter: joint origin xyz and rpy, mass, COM, inertia moments and
  // products, on different bodies.
  const Parameters<double>& p = model.parameters;
  const int n = model.nv();
  VecX<double> x(p.size());
  p.toVector(x.data());
  const int b1 = n - 1, j1 = n - 2, j2 = 7;
  int b2 = n / 2 + 3;
  while (p.bodies[b2].mass <= 0.0) ++b2;  // a massless body's COM has no effect
  const std::vector<int> index = {
      Parameters<double>::jointOffset(j1) + 1,  // origin y
      Parameters<double>::jointOffset(j2) + 3,  // roll
      Parameters<double>::jointOffset(j1) + 5,  // yaw
      p.bodyOffset(b1) + 0,                     // mass
      p.bodyOffset(b2) + 1,                     // com x
      p.bodyOffset(b1) + 3,                     // com z
      p.bodyOffset(b2) + 5,                     // iyy
      p.bodyOffset(b1) + 8,                     // ixz
  };
  VecX<Jet> xj = x.cast<Jet>();
  for (int k = 0; k < 8; ++k) xj[index[k]].v[k] = 1.0;
  const Parameters<Jet> pj = Parameters<Jet>::fromVector(xj.data(), n);
  const VecX<Jet> out = dynamicsOutputs(model, pj, VecX<Jet>(q.cast<Jet>()), VecX<Jet>(qd.cast<Jet>()));
  const double h = 1e-6;
  for (int k = 0; k < 8; ++k) {
    VecX<double> xp = x, xm = x;
    xp[index[k]] += h;
    xm[index[k]] -= h;
    const VecX<double> fd = (dynamicsOutputs(model, Parameters<double>::fromVector(xp.data(), n), q, qd) -
                             dynamicsOutputs(model, Parameters<double>::fromVector(xm.data(), n), q, qd)) /
                            (2 * h);
    EXPECT_GT(fd.cwiseAbs().maxCoeff(), 1e-6) << "parameter " << k << " has no effect";
    EXPECT_LT(relErr(derivative(out, k), fd), 1e-6) << "parameter " << k;
  }
}

TEST_P(JetPath, ParameterVectorRoundTrips) {
  VecX<double> x(model.parameters.size());
  model.parameters.toVector(x.data());
  const Parameters<double> back = Parameters<double>::fromVector(x.data(), model.nv());
  EXPECT_LT(relErr(dynamicsOutputs(model, back, q, qd), dynamicsOutputs(model, model.parameters, q, qd)), 1e-14);
}

INSTANTIATE_TEST_SUITE_P(RandomTrees, JetPath, ::testing::Values(21u, 22u, 23u));

}  // namespace
