#include "rea/elim/problem.hpp"
#include "rea/elim/quality.hpp"
#include "problem_detail.hpp"

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <ceres/ceres.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <thread>

namespace rea::elim {

namespace {

bool present(const Eigen::Matrix3Xd& frame, int column) { return frame.col(column).allFinite(); }

template <class Fn>
void parallelFrames(int count, int threads, Fn fn) {
  threads = std::max(1, std::min(threads, count));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t)
    pool.emplace_back(
        [&fn, t, count, threads] { fn(t, int(long(count) * t / threads), int(long(count) * (t + 1) / threads)); });
  fn(0, 0, int(long(count) / threads));
  for (std::thread& th : pool) th.join();
}

}  // namespace

void ReaProblem::setHorizon(int frames) const {
  horizon_ = std::clamp(frames, 2, int(times_.size()));
  horizon_times_ = times_.head(horizon_);
  rows_markers_ = 3 * int(tracked_.size()) * horizon_;
  rows_limits_ = int(limits_.size()) * horizon_;
}

std::vector<ReaProblem::LimitRow> ReaProblem::limitRows(const Rollout& rollout) const {
  std::vector<LimitRow> out;
  const double s = std::sqrt(weights_.joint_limits);
  for (int f = 0; f < int(rollout.q.rows()); ++f)
    for (size_t k = 0; k < limits_.size(); ++k) {
      const Limit& l = limits_[k];
      const double q = rollout.q(f, l.coordinate);
      if (q > l.upper)
        out.push_back({f, int(k), s * (q - l.upper), s});
      else if (q < l.lower)
        out.push_back({f, int(k), s * (q - l.lower), s});
    }
  return out;
}

ReaProblem::ReaProblem(const ClosedLoopModel& cl, const DesignLayout& layout, std::vector<TrackedMarker> markers,
                       const io::MarkerTable& measured, Eigen::VectorXd frame_times, IntegratorOptions integrator,
                       CostWeights weights)
    : cl_(cl),
      layout_(layout),
      markers_(std::move(markers)),
      measured_(measured.frames),
      times_(std::move(frame_times)),
      integrator_(integrator),
      weights_(weights) {
  for (size_t k = 0; k < markers_.size(); ++k)
    if (markers_[k].weight > 0.0) tracked_.push_back(int(k));
  horizon_ = int(times_.size());
  horizon_times_ = times_;
  rows_markers_ = 3 * int(tracked_.size()) * horizon_;
  const std::vector<int>& independent = cl.reduction.independent();
  for (int j = 6; j < cl.n(); ++j)
    if (cl.model->joints[independent[j]].type == model::JointType::Revolute) rotational_.push_back(j);
  for (int j = 3; j < 6; ++j) rotational_.insert(rotational_.begin() + (j - 3), j);
  rows_periodicity_ = weights_.periodicity > 0.0 ? int(rotational_.size()) : 0;
  rows_parameters_ = weights_.parameter_deviation > 0.0 ? layout.paramCount() : 0;
  rows_gains_ = weights_.gain_deviation > 0.0 ? layout.count(VarGroup::Gain) : 0;
  for (int i = 0; i < layout.size(); ++i) {
    const VarGroup g = layout.variables()[i].group;
    if (g == VarGroup::JointPosition || g == VarGroup::JointOrientation) joint_params_.push_back(i);
  }
  if (weights_.joint_limits > 0.0)
    for (int j = 6; j < cl.n(); ++j) {  // the pelvis's six are the body's place in the lab
      const model::Joint& joint = cl.model->joints[independent[j]];
      if (joint.lower > -1e299 || joint.upper < 1e299) limits_.push_back({j, joint.lower, joint.upper});
    }
  rows_limits_ = int(limits_.size()) * horizon_;
}

void ReaProblem::otherResiduals(const Eigen::VectorXd& p, const Rollout& rollout, Eigen::VectorXd& r) const {
  int row = rows_markers_;
  const double sp = std::sqrt(weights_.periodicity), tol = weights_.periodicity_tolerance_rad;
  const int last = int(rollout.q.rows()) - 1;
  const bool whole = horizon_ == int(times_.size());  // periodicity: only over the whole window
  for (int i = 0; i < rows_periodicity_; ++i, ++row) {
    const int j = rotational_[i];
    const double d = rollout.q(last, j) - rollout.q(0, j);
    r[row] = whole && std::abs(d) > tol ? sp * (d - std::copysign(tol, d)) : 0.0;
  }
  for (const DeviationRow& d : deviationRows(p)) r[row++] = d.residual;
  for (const LimitRow& l : limitRows(rollout)) r[row + l.frame * int(limits_.size()) + l.coordinate] = l.residual;
}

std::vector<ReaProblem::PenaltyRow> ReaProblem::penaltyRows(const Eigen::VectorXd& p, const Rollout& rollout,
                                                            const std::vector<Eigen::MatrixXd>& Sq,
                                                            const Eigen::VectorXd& r) const {
  std::vector<PenaltyRow> out;
  int row = rows_markers_;
  const double sp = std::sqrt(weights_.periodicity);
  const size_t last = size_t(horizon_ - 1);
  for (int i = 0; i < rows_periodicity_; ++i, ++row)  // zero inside the tolerance: no derivative
    if (r[row] != 0.0) out.push_back({row, -1, 0.0, sp * (Sq[last].row(rotational_[i]) - Sq[0].row(rotational_[i]))});
  for (const DeviationRow& d : deviationRows(p)) out.push_back({row++, d.column, d.derivative, {}});
  for (const LimitRow& l : limitRows(rollout))
    out.push_back({row + l.frame * int(limits_.size()) + l.coordinate, -1, 0.0,
                   l.sign * Sq[size_t(l.frame)].row(limits_[size_t(l.coordinate)].coordinate)});
  return out;
}

std::vector<ReaProblem::DeviationRow> ReaProblem::deviationRows(const Eigen::VectorXd& p) const {
  std::vector<DeviationRow> out;
  const double sd = std::sqrt(weights_.parameter_deviation);
  for (int k = 0; k < rows_parameters_; ++k) {
    const int c = layout_.paramOffset() + k;
    const DesignVariable& v = layout_.variables()[c];
    const double half = 0.5 * (v.upper - v.lower);
    out.push_back({c, sd * (p[c] - v.initial) / half, sd / half});
  }
  const double sg = std::sqrt(weights_.gain_deviation);
  for (int k = 0; k < rows_gains_; ++k) {
    const int c = layout_.offset(VarGroup::Gain) + k;
    out.push_back({c, sg * std::log(p[c] / layout_.variables()[c].initial), sg / p[c]});
  }
  return out;
}

std::vector<Eigen::Matrix3Xd> ReaProblem::modelMarkers(const Rollout& rollout,
                                                       const model::Parameters<double>& params) const {
  dynamics::Data<double> data(*cl_.model);
  Eigen::VectorXd q_full;
  std::vector<Eigen::Matrix3Xd> out(rollout.q.rows(), Eigen::Matrix3Xd(3, markers_.size()));
  for (int f = 0; f < int(rollout.q.rows()); ++f) {
    const Eigen::VectorXd q = rollout.q.row(f).transpose();
    cl_.reduction.expandPositions(q, q_full);
    dynamics::forwardKinematics(*cl_.model, params, data, q_full);
    for (size_t k = 0; k < markers_.size(); ++k)
      out[f].col(k) = dynamics::pointPosition(data, markers_[k].body, markers_[k].offset);
  }
  return out;
}

Eigen::MatrixXd ReaProblem::markerErrors(const Rollout& rollout, const model::Parameters<double>& params) const {
  const std::vector<Eigen::Matrix3Xd> model_markers = modelMarkers(rollout, params);
  Eigen::MatrixXd e(model_markers.size(), markers_.size());
  for (size_t f = 0; f < model_markers.size(); ++f)
    for (size_t k = 0; k < markers_.size(); ++k)
      e(f, k) = present(measured_[f], markers_[k].column)
                    ? (model_markers[f].col(k) - measured_[f].col(markers_[k].column)).norm()
                    : NAN;
  return e;
}

namespace {
constexpr double kFrozenSlack = 0.1;
}  // namespace

Rollout ReaProblem::residuals(const Eigen::VectorXd& p, Eigen::VectorXd& r) const {
  if (cl_.estimated.schedule.empty()) return residualsOf(p, r);
  // A trial step is judged with the edges of the point it starts from (the smooth model the last
  // Jacobian belongs to), unless its own edges (the true cost) make it more than kFrozenSlack
  // worse: far from its start the frozen edges can carry loads no contact gives (a pull), and LM
  // must not accept a step only the frozen model likes. Judged by the true cost alone, LM
  // crawled over the kinks the edges' switching puts into it (the opencap walking cycle: 200+
  // iterations unconverged at 8.1 mm; this way 108 to convergence at 7.3 mm).
  Rollout frozen = residualsOf(p, r);
  EdgeSchedule kept;
  std::swap(kept, cl_.estimated.schedule);
  Eigen::VectorXd r_true;
  Rollout ro;
  try {
    ro = residualsOf(p, r_true);
  } catch (...) {
    std::swap(kept, cl_.estimated.schedule);
    throw;
  }
  std::swap(kept, cl_.estimated.schedule);
  if (r_true.squaredNorm() > (1.0 + kFrozenSlack) * r.squaredNorm()) {
    r = std::move(r_true);
    return ro;
  }
  return frozen;
}

Rollout ReaProblem::residualsOf(const Eigen::VectorXd& p, Eigen::VectorXd& r) const {
  DesignPoint point;
  layout_.scatter(p, point);
  Rollout ro = rollout(cl_, point, horizon_times_, integrator_);
  r.setZero(numResiduals());
  const std::vector<Eigen::Matrix3Xd> mm = modelMarkers(ro, point.params);
  int row = 0;
  for (int f = 0; f < horizon_; ++f)
    for (int k : tracked_) {
      const TrackedMarker& m = markers_[k];
      if (present(measured_[f], m.column))
        r.segment<3>(row) = std::sqrt(m.weight) * (mm[f].col(k) - measured_[f].col(m.column));
      row += 3;
    }
  otherResiduals(p, ro, r);
  return ro;
}

namespace {

/// Per-thread workspace of the marker rows.
struct FrameWork {
  dynamics::Data<double> data;
  dynamics::Data<Jet8> jdata;
  Eigen::VectorXd q_full;
  VecX<Jet8> jq;
  Eigen::Matrix<double, 3, Eigen::Dynamic> Jp;
  std::vector<Jet8> flat, pj;
  model::Parameters<Jet8> jparams;
  explicit FrameWork(const model::Model& m) : data(m), jdata(m), jq(m.nv()), Jp(3, m.nv()) {}
};

}  // namespace

void ReaProblem::frameRows(int f, const Eigen::VectorXd& q, const model::Parameters<double>& params,
                           const std::vector<Jet8>& p_jet, Eigen::MatrixXd& B, Eigen::VectorXd& r) const {
  thread_local std::unique_ptr<FrameWork> w;
  if (!w || w->data.M.rows() != cl_.model->nv()) w = std::make_unique<FrameWork>(*cl_.model);
  const int n = cl_.n(), nj = int(joint_params_.size()), rows = 3 * int(tracked_.size());
  const dynamics::CoordinateReduction& red = cl_.reduction;
  B.setZero(rows, n + nj);
  r.setZero(rows);
  red.expandPositions(q, w->q_full);
  dynamics::forwardKinematics(*cl_.model, params, w->data, w->q_full);
  for (size_t t = 0; t < tracked_.size(); ++t) {
    const TrackedMarker& m = markers_[tracked_[t]];
    if (!present(measured_[f], m.column)) continue;
    const double s = std::sqrt(m.weight);
    const Vec3<double> x = dynamics::pointPosition(w->data, m.body, m.offset);
    r.segment<3>(3 * t) = s * (x - measured_[f].col(m.column));
    dynamics::pointJacobian(*cl_.model, w->data, m.body, x, w->Jp);
    for (int i = 0; i < red.nFull(); ++i)
      B.block<3, 1>(3 * t, red.reducedIndexOf(i)) += s * red.factorOf(i) * w->Jp.col(i);
  }
  if (nj == 0) return;
  // Joint-origin parameters move the markers directly: Jets through forward kinematics.
  const int np = layout_.paramCount(), p0 = layout_.paramOffset();
  w->pj = p_jet;
  for (int i = 0; i < red.nFull(); ++i) w->jq[i] = Jet8(w->q_full[i]);
  for (int d0 = 0; d0 < nj; d0 += 8) {
    for (int k = 0; k < np; ++k) w->pj[k].v.setZero();
    for (int k = 0; k < 8 && d0 + k < nj; ++k) w->pj[joint_params_[d0 + k] - p0].v[k] = 1.0;
    layout_.scatterParameters(w->pj.data(), w->flat, w->jparams);
    dynamics::forwardKinematics(*cl_.model, w->jparams, w->jdata, w->jq);
    for (size_t t = 0; t < tracked_.size(); ++t) {
      const TrackedMarker& m = markers_[tracked_[t]];
      if (!present(measured_[f], m.column)) continue;
      const double s = std::sqrt(m.weight);
      const Vec3<Jet8> local = m.offset.cast<Jet8>();
      const Vec3<Jet8> x = dynamics::pointPosition(w->jdata, m.body, local);
      for (int k = 0; k < 8 && d0 + k < nj; ++k)
        for (int a = 0; a < 3; ++a) B(3 * t + a, n + d0 + k) = s * x[a].v[k];
    }
  }
}

Rollout ReaProblem::sensitivities(const Eigen::VectorXd& p, std::vector<Eigen::MatrixXd>& Sq, DesignPoint& point,
                                  std::vector<Jet8>& p_jet) const {
  if (!cl_.estimated.empty()) {  // Eq. 1e's edges of this point, frozen until the next Jacobian
    DesignPoint here;
    layout_.scatter(p, here);
    cl_.estimated.schedule = edgeScheduleOf(cl_, here, horizon_times_, integrator_.substeps);
  }
  Rollout ro = rolloutRk4WithSensitivities(cl_, layout_, p, horizon_times_, integrator_, Sq);
  layout_.scatter(p, point);
  p_jet.resize(layout_.paramCount());
  for (int k = 0; k < layout_.paramCount(); ++k) p_jet[k] = Jet8(p[layout_.paramOffset() + k]);
  return ro;
}

Rollout ReaProblem::normalEquations(const Eigen::VectorXd& p, Eigen::VectorXd& r, Eigen::MatrixXd& H,
                                    Eigen::VectorXd& g) const {
  const int N = layout_.size(), n = cl_.n(), nj = int(joint_params_.size());
  const int frames = horizon_, rows = 3 * int(tracked_.size());
  std::vector<Eigen::MatrixXd> Sq;
  DesignPoint point;
  std::vector<Jet8> p_jet;
  Rollout ro = sensitivities(p, Sq, point, p_jet);
  r.setZero(numResiduals());
  const int threads = std::max(1, integrator_.threads);
  std::vector<Eigen::MatrixXd> Hs(threads, Eigen::MatrixXd::Zero(N, N));
  std::vector<Eigen::VectorXd> gs(threads, Eigen::VectorXd::Zero(N));
  std::vector<Eigen::MatrixXd> Ts(threads, Eigen::MatrixXd::Zero(N, nj)), Gjj(threads, Eigen::MatrixXd::Zero(nj, nj));
  parallelFrames(frames, threads, [&](int t, int begin, int end) {
    // Frame f's rows are J_f = B_q Sq_f + B_j Sel (Sel picks the joint-origin variables, which
    // move markers directly). With B_q = Q R_q (R_q: n x n),
    //   J_fᵀ J_f = (R_q Sq_f)ᵀ (R_q Sq_f) + [Sq_fᵀ B_qᵀ B_j] Sel + Selᵀ [..]ᵀ + Selᵀ B_jᵀ B_j Sel,
    // so the dense rank update takes n rows per frame, not 3 per marker; the n R_q Sq_f rows of
    // this thread's frames are stacked for one update.
    const int k = std::min(rows, n);
    Eigen::MatrixXd W(k * (end - begin), N), B, Rq;
    Eigen::VectorXd rf;
    for (int f = begin; f < end; ++f) {
      frameRows(f, ro.q.row(f).transpose(), point.params, p_jet, B, rf);
      r.segment(3 * int(tracked_.size()) * f, rows) = rf;
      const Eigen::VectorXd u = B.transpose() * rf;
      gs[t].noalias() += Sq[f].transpose() * u.head(n);
      for (int j = 0; j < nj; ++j) gs[t][joint_params_[j]] += u[n + j];
      if (rows > n) {
        Eigen::HouseholderQR<Eigen::MatrixXd> qr(B.leftCols(n));
        Rq = qr.matrixQR().topRows(k).triangularView<Eigen::Upper>();
      } else {
        Rq = B.leftCols(n);
      }
      W.middleRows(k * (f - begin), k).noalias() = Rq * Sq[f];
      if (nj > 0) {
        const Eigen::MatrixXd Gqj = B.leftCols(n).transpose() * B.rightCols(nj);
        Ts[t].noalias() += Sq[f].transpose() * Gqj;
        Gjj[t].noalias() += B.rightCols(nj).transpose() * B.rightCols(nj);
      }
    }
    Hs[t].selfadjointView<Eigen::Lower>().rankUpdate(W.transpose());
  });
  H = Hs[0];
  g = gs[0];
  for (int t = 1; t < threads; ++t) {
    H += Hs[t];
    g += gs[t];
    Ts[0] += Ts[t];
    Gjj[0] += Gjj[t];
  }
  H.triangularView<Eigen::StrictlyUpper>() = H.transpose();
  for (int a = 0; a < nj; ++a) {
    H.col(joint_params_[a]) += Ts[0].col(a);
    H.row(joint_params_[a]) += Ts[0].col(a).transpose();
    for (int b = 0; b < nj; ++b) H(joint_params_[a], joint_params_[b]) += Gjj[0](a, b);
  }
  otherResiduals(p, ro, r);
  // The penalty rows: single entries on the diagonal, the dense ones in one rank update.
  const std::vector<PenaltyRow> penalties = penaltyRows(p, ro, Sq, r);
  long dense = 0;
  for (const PenaltyRow& pr : penalties) dense += pr.column < 0;
  Eigen::MatrixXd Jd(dense, N);
  dense = 0;
  for (const PenaltyRow& pr : penalties) {
    if (pr.column >= 0) {
      H(pr.column, pr.column) += pr.value * pr.value;
      g[pr.column] += pr.value * r[pr.row];
    } else {
      Jd.row(dense++) = pr.dense;
      g.noalias() += pr.dense.transpose() * r[pr.row];
    }
  }
  if (dense > 0) H.selfadjointView<Eigen::Lower>().rankUpdate(Jd.transpose());
  H.triangularView<Eigen::StrictlyUpper>() = H.transpose();  // exactly symmetric
  return ro;
}

Rollout ReaProblem::jacobian(const Eigen::VectorXd& p, Eigen::VectorXd& r, Eigen::MatrixXd& J) const {
  const int N = layout_.size(), n = cl_.n(), nj = int(joint_params_.size());
  const int frames = horizon_, rows = 3 * int(tracked_.size());
  std::vector<Eigen::MatrixXd> Sq;
  DesignPoint point;
  std::vector<Jet8> p_jet;
  Rollout ro = sensitivities(p, Sq, point, p_jet);
  r.setZero(numResiduals());
  J.setZero(numResiduals(), N);
  Eigen::MatrixXd B;
  Eigen::VectorXd rf;
  for (int f = 0; f < frames; ++f) {
    frameRows(f, ro.q.row(f).transpose(), point.params, p_jet, B, rf);
    r.segment(rows * f, rows) = rf;
    J.middleRows(rows * f, rows) = B.leftCols(n) * Sq[f];
    for (int j = 0; j < nj; ++j) J.block(rows * f, joint_params_[j], rows, 1) += B.col(n + j);
  }
  otherResiduals(p, ro, r);
  for (const PenaltyRow& pr : penaltyRows(p, ro, Sq, r)) {
    if (pr.column >= 0)
      J(pr.row, pr.column) = pr.value;
    else
      J.row(pr.row) = pr.dense;
  }
  return ro;
}

namespace detail {

/// Adds one trial's squared unweighted marker distances (|r_m|² / w_m, rows from `row`) and
/// their count: the marker RMS from weighted residual rows.
void addMarkerSquares(const ReaProblem& problem, const Eigen::VectorXd& r, long row, double& sum, long& count) {
  std::vector<double> w;
  for (const TrackedMarker& m : problem.markers())
    if (m.weight > 0.0) w.push_back(m.weight);
  const int frames = problem.horizon();
  for (int f = 0; f < frames; ++f)
    for (double wk : w) {
      const double d2 = r.segment<3>(row).squaredNorm() / wk;
      if (d2 > 0.0) {
        sum += d2;
        ++count;
      }
      row += 3;
    }
}

}  // namespace detail

double TrialLeastSquares::markerRmsMm(const Eigen::VectorXd& r) const {
  double sum = 0.0;
  long count = 0;
  detail::addMarkerSquares(problem_, r, 0, sum, count);
  return count ? 1000.0 * std::sqrt(sum / count) : 0.0;
}

}  // namespace rea::elim
