#include "rea/elim/rollout.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <thread>

#include "inertial_columns.hpp"
#include "rea/dynamics/derivatives.hpp"
#include "rhs.hpp"

namespace rea::elim {

namespace {

using detail::checkState;
using detail::Rhs;

struct StageArg {
  double t = 0.0;
  Eigen::VectorXd q, v;
};

/// RK4 over the frame times; `on_stage(t, q, v)` sees every stage argument in order.
template <class OnStage>
Rollout rk4Loop(const ClosedLoopModel& cl, const DesignPoint& point, const Eigen::VectorXd& frame_times, int substeps,
                OnStage on_stage) {
  const int n = cl.n(), frames = int(frame_times.size());
  Rhs f(cl, point);
  Rollout r;
  r.times = frame_times;
  r.q.resize(frames, n);
  r.v.resize(frames, n);
  Eigen::VectorXd q = point.q0, v = point.v0, qs(n), vs(n);
  Eigen::VectorXd k1q(n), k1v(n), k2q(n), k2v(n), k3q(n), k3v(n), k4q(n), k4v(n);
  checkState(cl, 0.0, q, v);
  r.q.row(0) = q.transpose();
  r.v.row(0) = v.transpose();
  for (int fr = 0; fr + 1 < frames; ++fr) {
    const double h = (frame_times[fr + 1] - frame_times[fr]) / substeps;
    for (int s = 0; s < substeps; ++s) {
      const double t = frame_times[fr] + s * h;
      on_stage(t, q, v);
      k1q = v;
      k1v = f(t, q, v);
      qs = q + 0.5 * h * k1q;
      vs = v + 0.5 * h * k1v;
      on_stage(t + 0.5 * h, qs, vs);
      k2q = vs;
      k2v = f(t + 0.5 * h, qs, vs);
      qs = q + 0.5 * h * k2q;
      vs = v + 0.5 * h * k2v;
      on_stage(t + 0.5 * h, qs, vs);
      k3q = vs;
      k3v = f(t + 0.5 * h, qs, vs);
      qs = q + h * k3q;
      vs = v + h * k3v;
      on_stage(t + h, qs, vs);
      k4q = vs;
      k4v = f(t + h, qs, vs);
      q += (h / 6.0) * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
      v += (h / 6.0) * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
      checkState(cl, t + h, q, v);
    }
    r.q.row(fr + 1) = q.transpose();
    r.v.row(fr + 1) = v.transpose();
  }
  f(frame_times[frames - 1], q, v);  // the residual at the last frame (the others are stages)
  r.max_residual_force = f.max_force;
  r.max_residual_moment = f.max_moment;
  r.stages = f.evaluations;
  return r;
}

/// ∂q̈/∂(q, q̇, p) at one stage, in the compact form the propagation reads.
struct StageDerivatives {
  Eigen::MatrixXd Fx;   ///< n x 2n: [∂q̈/∂q, ∂q̈/∂q̇]
  Eigen::MatrixXd P;    ///< n x n: Eq. 1's projector (curve columns: P e_j c_jk)
  Eigen::MatrixXd C;    ///< n x 20: c_jk = φ_k + kv_j Φ1_k + kp_j Φ2_k, times the layout's basis
  Eigen::MatrixXd Fg;   ///< n x gains: ∂q̈/∂kp_g
  Eigen::MatrixXd Fpi;  ///< n x parameters: ∂q̈/∂π
};

/// Per-thread workspace of the stage derivatives.
struct DerivativeWork {
  ClosedLoopWork<double> dwork;
  ClosedLoopWork<Jet8> jwork;
  CurvePoint ref;
  Eigen::VectorXd qdd;
  VecX<Jet8> q, v, qdd_jet;
  std::vector<Jet8> flat, pj;
  model::Parameters<Jet8> params_plain, params_seeded;
  Eigen::Matrix<double, Eigen::Dynamic, 6> Aplus;
  RootRows<double> dA;
  Vec6<double> db, u;
  Eigen::VectorXd dstar, gain_dir;
  Eigen::MatrixXd C0;  ///< n x terms: the curve terms in the paper's coefficients a
  detail::InertialColumns inertial;
  std::vector<int> jet_params;  ///< parameter variables the Jet path differentiates
  /// Joint-placement parameters (Mod 4's joint positions and orientations), analytic through
  /// placementScrew where the root chain is massless; jet_only: the rest of jet_params.
  struct Placement {
    int param, joint, component;
  };
  std::vector<Placement> placements;
  std::vector<int> jet_only;
  std::vector<int> jet_dirs;  ///< this stage's Jet directions: q, q̇ (0..2n−1), 2n + parameter
  Mat6<Jet8> Djet;
  // The analytic state columns' workspace (full-model vectors, reduced 6 x n and n x n blocks).
  Eigen::VectorXd v_full, qdd_full;
  dynamics::WholeBodyForceDerivatives<double> wb;
  Eigen::Matrix<double, 6, Eigen::Dynamic> Uq, Uv;
  Eigen::MatrixXd Dq;
  Eigen::Matrix<double, Eigen::Dynamic, 6> AplusSt;
  Eigen::VectorXd dAty_full, dAty_reduced;

  DerivativeWork(const ClosedLoopModel& cl, const DesignLayout& layout, const Eigen::VectorXd& p)
      : dwork(cl),
        jwork(cl),
        ref(cl.n(), layout.curveBasis().rows()),
        qdd(cl.n()),
        q(cl.n()),
        v(cl.n()),
        qdd_jet(cl.n()),
        pj(layout.paramCount()),
        Aplus(cl.n(), 6),
        dA(6, cl.n()),
        dstar(cl.n()),
        gain_dir(cl.n()),
        C0(cl.n(), layout.curveBasis().rows()),
        inertial(cl, layout, p),
        v_full(cl.reduction.nFull()),
        qdd_full(cl.reduction.nFull()),
        wb(cl.reduction.nFull()),
        Uq(6, cl.n()),
        Uv(6, cl.n()),
        Dq(cl.n(), cl.n()),
        AplusSt(cl.n(), 6),
        dAty_full(cl.reduction.nFull()),
        dAty_reduced(cl.n()) {
    std::vector<bool> done(layout.paramCount(), false);
    for (int k : inertial.handled()) done[k] = true;
    const int joint_entries = model::Parameters<double>::kPerJoint * cl.reduction.nFull();
    for (int k = 0; k < layout.paramCount(); ++k) {
      if (done[k]) continue;
      jet_params.push_back(k);
      const int flat = layout.variables()[layout.paramOffset() + k].index;
      if (flat < joint_entries)
        placements.push_back(
            {k, flat / model::Parameters<double>::kPerJoint, flat % model::Parameters<double>::kPerJoint});
      else
        jet_only.push_back(k);
    }
    for (int k = 0; k < layout.paramCount(); ++k) pj[k] = Jet8(p[layout.paramOffset() + k]);
    layout.scatterParameters(pj.data(), flat, params_plain);
  }
};

/// F_x's state columns and the joint placements' F_p columns from the analytic whole-body force
/// derivatives (massless root chain): with A = St A' (the root rows are the whole-body force F
/// along the root axes),
///   dA q̈ + db = St dF   (A q̈ + b = 0 removes dSt's term),
///   P dAᵀy = P Gᵀ dA'ᵀ (Stᵀ y)   (P removes the rest, which lies in A's row space),
/// and reduced directions are the full ones combined by G (2BJM-D's coupled coordinates).
void analyticColumns(const ClosedLoopModel& cl, const DesignPoint& point, const StageArg& arg, DerivativeWork& w,
                     StageDerivatives& d) {
  const dynamics::CoordinateReduction& red = cl.reduction;
  const int n = cl.n(), nf = red.nFull();
  const dynamics::Data<double>& data = w.dwork.data;
  red.expandVelocities(arg.v, w.v_full);
  red.expandVelocities(w.qdd, w.qdd_full);
  Eigen::Matrix<double, 6, 6> St;
  for (int j = 0; j < 6; ++j) St.row(j) = data.Sw[j].transpose();
  const Vec6<double> y_world = St.transpose() * w.dwork.y;
  dynamics::wholeBodyForceDerivatives(*cl.model, data, w.v_full, w.qdd_full, cl.gravity, y_world, w.wb);
  w.Uq.setZero();
  w.Uv.setZero();
  w.Dq.setZero();
  for (int i = 0; i < nf; ++i) {
    const int k = red.reducedIndexOf(i);
    const double g = red.factorOf(i);
    w.Uq.col(k) += g * w.wb.dF_dq.col(i);
    w.Uv.col(k) += g * w.wb.dF_dv.col(i);
    for (int j = 0; j < nf; ++j) w.Dq(red.reducedIndexOf(j), k) += red.factorOf(j) * g * w.wb.dAty_dq(j, i);
  }
  for (int k = 0; k < n; ++k) w.Dq(k, k) += point.kp[k];  // dq̈* = −kp dq (Eq. 2)
  w.AplusSt.noalias() = w.Aplus * St;
  d.Fx.leftCols(n).noalias() = -d.P * w.Dq;
  d.Fx.leftCols(n).noalias() -= w.AplusSt * w.Uq;
  d.Fx.rightCols(n).noalias() = -d.P * point.kv.asDiagonal();  // dq̈* = −kv dq̇
  d.Fx.rightCols(n).noalias() -= w.AplusSt * w.Uv;
  // Joint placements: the same with the subtree displaced by the placement's screw.
  for (const DerivativeWork::Placement& pl : w.placements) {
    const Vec6<double> xi = dynamics::placementScrew(*cl.model, point.params, data, pl.joint, pl.component);
    Vec6<double> dF;
    dynamics::subtreeDisplacementDerivatives(*cl.model, data, w.wb, pl.joint, xi, y_world, dF, w.dAty_full);
    red.reduceVector(w.dAty_full, w.dAty_reduced);
    auto col = d.Fpi.col(pl.param);
    col.noalias() = -d.P * w.dAty_reduced;
    col.noalias() -= w.AplusSt * dF;
  }
}

void stageDerivatives(const ClosedLoopModel& cl, const DesignLayout& layout, const DesignPoint& point,
                      const StageArg& arg, DerivativeWork& w, StageDerivatives& d) {
  const int n = cl.n(), np = layout.paramCount(), G = layout.count(VarGroup::Gain);
  point.curves.evaluate(arg.t, w.ref);
  closedLoopAcceleration<double>(cl, point.params, arg.t, arg.q, arg.v, w.ref, point.kp, point.kv, w.dwork, w.qdd);
  // Eq. 1's projector and A⁺ (Eq. 1e's generalisation while an estimated load is active).
  rootNullProjector(w.dwork.A, w.dwork.F, d.P, w.Aplus);
  for (int j = 0; j < n; ++j)
    for (int k = 0; k < w.C0.cols(); ++k)
      w.C0(j, k) = w.ref.phi[k] + point.kv[j] * w.ref.Phi1[k] + point.kp[j] * w.ref.Phi2[k];
  d.C.noalias() = w.C0 * layout.curveBasis();  // the curve variables' basis (identity: the paper's a)
  d.Fg.setZero(n, G);
  for (int g = 0; g < G; ++g) {
    Eigen::VectorXd& u = w.gain_dir;
    u.setZero();
    for (int j = 0; j < n; ++j)
      if (layout.gainGroups().group_of[j] == g)
        u[j] = (w.ref.q[j] - arg.q[j]) + (w.ref.v[j] - arg.v[j]) / std::sqrt(point.kp[j]);
    d.Fg.col(g).noalias() = d.P * u;
  }
  // Jets only through the root rows: with q̈ = q̈* − Aᵀy and A q̈ + b = 0 (Eq. 1),
  //   dq̈ = P (dq̈* − dAᵀ y) − A⁺ (dA q̈ + db),
  // where dq̈* = −kp dq − kv dq̇ (Eq. 2) and A⁺ = Aᵀ(AAᵀ)⁻¹. State directions 0..2n−1, then
  // the joint-origin parameters (inertial ones are linear: InertialColumns).
  d.Fx.resize(n, 2 * n);
  d.Fpi.resize(n, np);
  w.inertial.fill(point.params, arg.q, arg.v, w.qdd, w.dwork.y, d.P, w.Aplus, d.Fpi);
  // State and joint-placement directions analytically where the root chain is massless (every
  // shipped model); otherwise, and for any other parameter, by Jets.
  const bool analytic = dynamics::rootChainIsMassless(w.dwork.data);
  if (analytic) analyticColumns(cl, point, arg, w, d);
  // With an estimated load (Eq. 1e) A q̈ + b = Fw ≠ 0, so the analytic columns leave out dSt's
  // terms; but those cancel: the load's wrench basis X is fixed in the world, so with D =
  // α s² St X Xᵀ Stᵀ the dSt parts of dA q̈ + db − dD y and of P̃ dAᵀy are equal and opposite,
  // and the analytic columns hold with K's P̃ and Ã⁺ (tested against central differences). The
  // Jet path (massive root chains) takes dD y explicitly.
  std::vector<int>& dirs = w.jet_dirs;
  dirs.clear();
  if (!analytic)
    for (int k = 0; k < 2 * n; ++k) dirs.push_back(k);
  for (int k : analytic ? w.jet_only : w.jet_params) dirs.push_back(2 * n + k);
  const bool estimated = w.dwork.est.any;
  for (size_t d0 = 0; d0 < dirs.size(); d0 += 8) {
    for (int j = 0; j < n; ++j) {
      w.q[j] = Jet8(arg.q[j]);
      w.v[j] = Jet8(arg.v[j]);
    }
    bool seeded_params = false;
    for (size_t k = 0; k < 8 && d0 + k < dirs.size(); ++k) {
      const int dir = dirs[d0 + k];
      if (dir < n)
        w.q[dir].v[k] = 1.0;
      else if (dir < 2 * n)
        w.v[dir - n].v[k] = 1.0;
      else
        seeded_params = true;
    }
    const model::Parameters<Jet8>* params = &w.params_plain;
    if (seeded_params) {
      for (int m = 0; m < np; ++m) w.pj[m].v.setZero();
      for (size_t k = 0; k < 8 && d0 + k < dirs.size(); ++k)
        if (dirs[d0 + k] >= 2 * n) w.pj[dirs[d0 + k] - 2 * n].v[k] = 1.0;
      layout.scatterParameters(w.pj.data(), w.flat, w.params_seeded);
      params = &w.params_seeded;
    }
    reducedRootRows<Jet8>(cl, *params, arg.t, w.q, w.v, w.jwork);
    if (estimated) w.Djet = estimateMatrix<Jet8>(cl.estimated, w.dwork.est, rootSubspaces(w.jwork.data));
    for (size_t k = 0; k < 8 && d0 + k < dirs.size(); ++k) {
      const int dir = dirs[d0 + k];
      for (int i = 0; i < 6; ++i) {
        w.db[i] = w.jwork.b[i].v[k];
        for (int j = 0; j < n; ++j) w.dA(i, j) = w.jwork.A(i, j).v[k];
      }
      w.u.noalias() = w.dA * w.qdd;
      w.u += w.db;
      if (estimated)  // Eq. 1e: dq̈ = P̃ (dq̈* − dAᵀy) − Ã⁺ (dA q̈ + db − dD y)
        for (int i = 0; i < 6; ++i)
          for (int j = 0; j < 6; ++j) w.u[i] -= w.Djet(i, j).v[k] * w.dwork.y[j];
      w.dstar.noalias() = -w.dA.transpose() * w.dwork.y;
      if (dir < n)
        w.dstar[dir] -= point.kp[dir];
      else if (dir < 2 * n)
        w.dstar[dir - n] -= point.kv[dir - n];
      auto col = dir < 2 * n ? d.Fx.col(dir) : d.Fpi.col(dir - 2 * n);
      col.noalias() = d.P * w.dstar;
      col.noalias() -= w.Aplus * w.u;
    }
  }
}

template <class Fn>
void parallelFor(int count, int threads, Fn fn) {
  threads = std::max(1, std::min(threads, count));
  if (threads == 1) {
    fn(0, 0, count);
    return;
  }
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) {
    const int begin = int(long(count) * t / threads), end = int(long(count) * (t + 1) / threads);
    pool.emplace_back([&fn, t, begin, end] { fn(t, begin, end); });
  }
  for (std::thread& th : pool) th.join();
}

/// F_p restricted to columns [c0, c1) of the design vector, at one stage.
void parameterColumns(const DesignLayout& layout, const StageDerivatives& d, int c0, int c1,
                      Eigen::Ref<Eigen::MatrixXd> Fp) {
  const int oc = layout.offset(VarGroup::Curve), nc = layout.count(VarGroup::Curve);
  const int og = layout.offset(VarGroup::Gain), ng = layout.count(VarGroup::Gain);
  const int op = layout.paramOffset();
  for (int c = c0; c < c1; ++c) {
    auto col = Fp.col(c - c0);
    if (c >= oc && c < oc + nc) {
      const int terms = int(d.C.cols()), j = (c - oc) / terms, k = (c - oc) % terms;
      col = d.P.col(j) * d.C(j, k);
    } else if (c >= og && c < og + ng) {
      col = d.Fg.col(c - og);
    } else if (c >= op) {
      col = d.Fpi.col(c - op);
    } else {
      col.setZero();
    }
  }
}

}  // namespace

namespace {

/// The free edges of every stance of `state`, for a schedule sample.
std::vector<std::vector<char>> freeEdgesOf(const EstimateState& state) {
  std::vector<std::vector<char>> out;
  for (const EstimateState::Stance& st : state.stances) out.push_back(st.free);
  return out;
}

/// Records samples at `times` (a stage time seen twice keeps its last evaluation's edges).
struct ScheduleRecorder {
  EdgeSchedule schedule;
  void add(double t, const EstimateState& state) {
    if (!schedule.times.empty() && std::abs(schedule.times.back() - t) < 1e-12) {
      schedule.free.back() = freeEdgesOf(state);
      return;
    }
    if (!schedule.times.empty() && t < schedule.times.back()) {  // the RK4 order revisits t + h/2
      const int k = schedule.nearest(t);
      if (std::abs(schedule.times[size_t(k)] - t) < 1e-12) schedule.free[size_t(k)] = freeEdgesOf(state);
      return;
    }
    schedule.times.push_back(t);
    schedule.free.push_back(freeEdgesOf(state));
  }
};

}  // namespace

EdgeSchedule edgeScheduleOf(const ClosedLoopModel& cl_in, const DesignPoint& point, const Eigen::VectorXd& frame_times,
                            int substeps) {
  if (cl_in.estimated.empty()) return {};
  ClosedLoopModel cl = cl_in;
  cl.estimated.schedule = EdgeSchedule();
  ClosedLoopWork<double> work(cl);
  CurvePoint ref(cl.n(), point.curves.terms());
  Eigen::VectorXd qdd(cl.n());
  ScheduleRecorder rec;
  rk4Loop(cl, point, frame_times, substeps, [&](double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
    point.curves.evaluate(t, ref);
    closedLoopAcceleration<double>(cl, point.params, t, q, v, ref, point.kp, point.kv, work, qdd);
    rec.add(t, work.est);
  });
  return rec.schedule;
}

Rollout rolloutRk4(const ClosedLoopModel& cl, const DesignPoint& point, const Eigen::VectorXd& frame_times,
                   int substeps) {
  return rk4Loop(cl, point, frame_times, substeps, [](double, const Eigen::VectorXd&, const Eigen::VectorXd&) {});
}

Rollout rollout(const ClosedLoopModel& cl, const DesignPoint& point, const Eigen::VectorXd& frame_times,
                const IntegratorOptions& options) {
  if (options.kind == Integrator::Cvodes) return rolloutCvodes(cl, point, frame_times, options);
  return rolloutRk4(cl, point, frame_times, options.substeps);
}

Rollout rolloutRk4WithSensitivities(const ClosedLoopModel& cl, const DesignLayout& layout, const Eigen::VectorXd& p,
                                    const Eigen::VectorXd& frame_times, const IntegratorOptions& options,
                                    std::vector<Eigen::MatrixXd>& Sq) {
  const int n = cl.n(), N = layout.size(), frames = int(frame_times.size());
  const int m = options.substeps;
  DesignPoint point;
  layout.scatter(p, point);
  // 1. The nominal rollout, keeping every stage argument (sized first: the loop copies into
  // them without allocating).
  std::vector<StageArg> stages(size_t(4) * m * (frames - 1), StageArg{0.0, Eigen::VectorXd(n), Eigen::VectorXd(n)});
  size_t next = 0;
  Rollout r = rk4Loop(cl, point, frame_times, m, [&](double t, const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
    StageArg& a = stages[next++];
    a.t = t;
    a.q = q;
    a.v = v;
  });
  // 2. Derivatives at every stage, in parallel over stages.
  std::vector<StageDerivatives> D(stages.size());
  parallelFor(int(stages.size()), options.threads, [&](int, int begin, int end) {
    DerivativeWork w(cl, layout, p);
    for (int s = begin; s < end; ++s) stageDerivatives(cl, layout, point, stages[s], w, D[s]);
  });
  // 3. Propagation of S through the RK4 stages, in parallel over column blocks.
  Sq.assign(frames, Eigen::MatrixXd(n, N));
  parallelFor(N, options.threads, [&](int, int c0, int c1) {
    const int nb = c1 - c0;
    Eigen::MatrixXd S = Eigen::MatrixXd::Zero(2 * n, nb), Sarg(2 * n, nb), K(2 * n, nb), acc(2 * n, nb);
    for (int c = c0; c < c1 && c < 2 * n; ++c) S(c, c - c0) = 1.0;
    auto stageK = [&](int s, const Eigen::MatrixXd& arg) {
      K.topRows(n) = arg.bottomRows(n);
      parameterColumns(layout, D[s], c0, c1, K.bottomRows(n));  // F_p, then F_x S onto it
      K.bottomRows(n).noalias() += D[s].Fx * arg;
    };
    Sq[0].middleCols(c0, nb) = S.topRows(n);
    int s = 0;
    for (int fr = 0; fr + 1 < frames; ++fr) {
      const double h = (frame_times[fr + 1] - frame_times[fr]) / m;
      for (int step = 0; step < m; ++step, s += 4) {
        stageK(s, S);
        acc = K;
        Sarg = S + (0.5 * h) * K;
        stageK(s + 1, Sarg);
        acc += 2.0 * K;
        Sarg = S + (0.5 * h) * K;
        stageK(s + 2, Sarg);
        acc += 2.0 * K;
        Sarg = S + h * K;
        stageK(s + 3, Sarg);
        acc += K;
        S += (h / 6.0) * acc;
      }
      Sq[fr + 1].middleCols(c0, nb) = S.topRows(n);
    }
  });
  return r;
}

}  // namespace rea::elim
