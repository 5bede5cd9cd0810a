// The REA's right-hand side, its derivatives, one sensitivity step and one Jacobian (normal
// equations) on the shipped 1BJM model walking the synthetic gait over one 1.1 s cycle at
// 100 Hz, with a constant weight-bearing load under the right foot.
//   bench_rea [google-benchmark flags]
#include <benchmark/benchmark.h>

#include <memory>

#include "rea/dynamics/derivatives.hpp"
#include "rea/model/urdf_loader.hpp"
#include "rea/synth/synthetic.hpp"
#include "rea/elim/closed_loop.hpp"
#include "rea/elim/problem.hpp"
#include "rea/elim/rollout.hpp"

namespace {

namespace R = rea::elim;
using rea::VecX;
namespace model = rea::model;
namespace prep = rea::prep;

struct Setup {
  model::Model model;
  std::unique_ptr<R::ClosedLoopModel> cl;
  R::DesignPoint point;
  Eigen::VectorXd times;
  Eigen::MatrixXd q;

  static Setup& get() {
    static Setup s = [] {
      Setup x;
      x.model = model::loadUrdfFile(std::string(REA_SOURCE_DIR) + "/models/rea_1bjm.urdf");
      R::GroundLoads loads;
      loads.times = Eigen::Vector2d(0.0, 2.0);
      R::GroundLoads::Track tr;
      tr.name = "right";
      tr.link = "calcn_r";
      tr.body = x.model.link("calcn_r").body;
      tr.force = Eigen::Matrix3Xd::Zero(3, 2);
      tr.force.row(1).setConstant(x.model.totalMass() * 9.80665);
      tr.point = Eigen::Matrix3Xd::Zero(3, 2);
      tr.torque = Eigen::Matrix3Xd::Zero(3, 2);
      loads.add(tr);
      x.cl = std::make_unique<R::ClosedLoopModel>(x.model, loads);
      prep::SyntheticOptions o;
      const double h = 1.0;
      const int frames = 111;
      x.times = Eigen::VectorXd::LinSpaced(frames, 0.0, o.period_s);
      x.q.resize(frames, x.model.nv());
      for (int f = 0; f < frames; ++f) x.q.row(f) = prep::gaitPose(x.model, x.times[f], o, h).transpose();
      x.point.curves = R::fitCurves(x.times, x.q, o.period_s);
      x.point.q0 = x.point.curves.q0;
      x.point.v0 = x.point.curves.v0;
      x.point.kp = Eigen::VectorXd::Constant(x.model.nv(), 100.0);
      x.point.kv = Eigen::VectorXd::Constant(x.model.nv(), 20.0);
      x.point.params = x.model.parameters;
      return x;
    }();
    return s;
  }
};

template <class S>
void BM_RightHandSide(benchmark::State& state) {
  Setup& s = Setup::get();
  const int n = s.model.nv();
  R::ClosedLoopWork<S> work(*s.cl);
  R::CurvePoint ref(n, s.point.curves.terms());
  s.point.curves.evaluate(0.3, ref);
  const model::Parameters<S> params = s.model.parameters.template cast<S>();
  VecX<S> q = s.point.q0.template cast<S>(), v = s.point.v0.template cast<S>(), qdd(n);
  if constexpr (!std::is_same_v<S, double>)
    for (int k = 0; k < 8; ++k) q[k].v[k] = 1.0;
  for (auto _ : state) {
    R::closedLoopAcceleration<S>(*s.cl, params, 0.3, q, v, ref, s.point.kp, s.point.kv, work, qdd);
    benchmark::DoNotOptimize(qdd.data());
  }
}
BENCHMARK_TEMPLATE(BM_RightHandSide, double);
BENCHMARK_TEMPLATE(BM_RightHandSide, R::Jet8);

// The state derivatives of one stage, analytic: the whole-body force derivatives for all 2n
// directions (after the double right-hand side, which leaves the kinematics and inertias) —
// against BM_RootRowsJet8 × ceil(2n / 8), what the Jet path took per stage.
void BM_WholeBodyForceDerivatives(benchmark::State& state) {
  Setup& s = Setup::get();
  const int n = s.model.nv();
  R::ClosedLoopWork<double> work(*s.cl);
  R::CurvePoint ref(n, s.point.curves.terms());
  s.point.curves.evaluate(0.3, ref);
  VecX<double> qdd(n);
  R::closedLoopAcceleration<double>(*s.cl, s.model.parameters, 0.3, s.point.q0, s.point.v0, ref, s.point.kp, s.point.kv,
                                    work, qdd);
  rea::dynamics::WholeBodyForceDerivatives<double> wb(n);
  const rea::Vec6<double> y = rea::Vec6<double>::Ones();
  for (auto _ : state) {
    rea::dynamics::wholeBodyForceDerivatives(s.model, work.data, s.point.v0, qdd, s.cl->gravity, y, wb);
    benchmark::DoNotOptimize(wb.dF_dq.data());
  }
}
BENCHMARK(BM_WholeBodyForceDerivatives);

// One Jet pass of the root rows (8 directions), the unit the Jet path paid per 8 state directions.
void BM_RootRowsJet8(benchmark::State& state) {
  Setup& s = Setup::get();
  R::ClosedLoopWork<R::Jet8> work(*s.cl);
  const model::Parameters<R::Jet8> params = s.model.parameters.template cast<R::Jet8>();
  VecX<R::Jet8> q = s.point.q0.template cast<R::Jet8>(), v = s.point.v0.template cast<R::Jet8>();
  for (int k = 0; k < 8; ++k) q[k].v[k] = 1.0;
  for (auto _ : state) {
    R::reducedRootRows<R::Jet8>(*s.cl, params, 0.3, q, v, work);
    benchmark::DoNotOptimize(work.b.data());
  }
}
BENCHMARK(BM_RootRowsJet8);

R::DesignLayout makeLayout(const Setup& s, const char* mods) {
  std::vector<std::string> names = s.model.coordinateNames();
  return R::DesignLayout(s.model, s.cl->reduction, R::ModSwitches::parse(mods), R::paperGainGroups(names), {}, {},
                         s.point);
}

void BM_Rollout(benchmark::State& state) {
  Setup& s = Setup::get();
  for (auto _ : state) {
    R::Rollout r = R::rolloutRk4(*s.cl, s.point, s.times, 2);
    benchmark::DoNotOptimize(r.q.data());
  }
}
BENCHMARK(BM_Rollout)->Unit(benchmark::kMillisecond);

void BM_Sensitivities(benchmark::State& state, const char* mods) {
  Setup& s = Setup::get();
  const R::DesignLayout layout = makeLayout(s, mods);
  const Eigen::VectorXd p = layout.initialVector();
  R::IntegratorOptions o;
  o.threads = int(state.range(0));
  std::vector<Eigen::MatrixXd> Sq;
  for (auto _ : state) {
    R::Rollout r = R::rolloutRk4WithSensitivities(*s.cl, layout, p, s.times, o, Sq);
    benchmark::DoNotOptimize(Sq.back().data());
  }
  state.counters["variables"] = layout.size();
}
BENCHMARK_CAPTURE(BM_Sensitivities, original, "none")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Sensitivities, mods1234, "1234")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
