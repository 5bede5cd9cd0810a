#include "rea/elim/problem.hpp"
#include "rea/elim/quality.hpp"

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
  int row = rows_markers_;
  const double sp = std::sqrt(weights_.periodicity);
  const int last = frames - 1;
  for (int i = 0; i < rows_periodicity_; ++i, ++row) {
    if (r[row] == 0.0) continue;
    const int j = rotational_[i];
    const Eigen::VectorXd Jrow = sp * (Sq[last].row(j) - Sq[0].row(j)).transpose();
    H.noalias() += Jrow * Jrow.transpose();
    g += Jrow * r[row];
  }
  for (const DeviationRow& d : deviationRows(p)) {
    H(d.column, d.column) += d.derivative * d.derivative;
    g[d.column] += d.derivative * d.residual;
  }
  // The joint-limit rows beyond a limit: one rank update of them all.
  const std::vector<LimitRow> active = limitRows(ro);
  if (!active.empty()) {
    Eigen::MatrixXd Jl(active.size(), N);
    for (size_t k = 0; k < active.size(); ++k) {
      const LimitRow& l = active[k];
      Jl.row(Eigen::Index(k)) = l.sign * Sq[size_t(l.frame)].row(limits_[size_t(l.coordinate)].coordinate);
      g.noalias() += Jl.row(Eigen::Index(k)).transpose() * l.residual;
    }
    H.selfadjointView<Eigen::Lower>().rankUpdate(Jl.transpose());
  }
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
  int row = rows_markers_;
  const double sp = std::sqrt(weights_.periodicity);
  for (int i = 0; i < rows_periodicity_; ++i, ++row)
    if (r[row] != 0.0) J.row(row) = sp * (Sq[frames - 1].row(rotational_[i]) - Sq[0].row(rotational_[i]));
  for (const DeviationRow& d : deviationRows(p)) J(row++, d.column) = d.derivative;
  for (const LimitRow& l : limitRows(ro))
    J.row(row + l.frame * int(limits_.size()) + l.coordinate) =
        l.sign * Sq[size_t(l.frame)].row(limits_[size_t(l.coordinate)].coordinate);
  return ro;
}

namespace {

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

}  // namespace

double TrialLeastSquares::markerRmsMm(const Eigen::VectorXd& r) const {
  double sum = 0.0;
  long count = 0;
  addMarkerSquares(problem_, r, 0, sum, count);
  return count ? 1000.0 * std::sqrt(sum / count) : 0.0;
}

// ------------------------------------------------------------- trials sharing the parameters

namespace {

/// The trials' residual vectors one after the other.
void stack(const std::vector<Eigen::VectorXd>& parts, Eigen::VectorXd& r) {
  long rows = 0;
  for (const Eigen::VectorXd& x : parts) rows += x.size();
  r.resize(rows);
  rows = 0;
  for (const Eigen::VectorXd& x : parts) {
    r.segment(rows, x.size()) = x;
    rows += x.size();
  }
}

}  // namespace

SharedParameterProblem::SharedParameterProblem(std::vector<const ReaProblem*> trials) : trials_(std::move(trials)) {
  if (trials_.empty()) throw std::invalid_argument("SharedParameterProblem: no trials");
  const DesignLayout& first = trials_[0]->layout();
  shared_count_ = first.paramCount();
  int offset = 0;
  for (size_t k = 0; k < trials_.size(); ++k) {
    const DesignLayout& l = trials_[k]->layout();
    if (l.paramCount() != shared_count_)
      throw std::invalid_argument("SharedParameterProblem: trial " + std::to_string(k + 1) + " has " +
                                  std::to_string(l.paramCount()) + " parameter variables, trial 1 " +
                                  std::to_string(shared_count_));
    for (int i = 0; i < shared_count_; ++i) {
      const DesignVariable &a = first.variables()[first.paramOffset() + i], &b = l.variables()[l.paramOffset() + i];
      if (a.name != b.name || a.initial != b.initial || a.lower != b.lower || a.upper != b.upper)
        throw std::invalid_argument("SharedParameterProblem: parameter variable '" + b.name + "' of trial " +
                                    std::to_string(k + 1) + " differs from trial 1's '" + a.name +
                                    "' (the trials need the same model and Mod 4 options)");
    }
    own_offset_.push_back(offset);
    for (int i = 0; i < l.paramOffset(); ++i) {
      DesignVariable v = l.variables()[i];
      v.name = "trial" + std::to_string(k + 1) + ":" + v.name;
      vars_.push_back(v);
    }
    offset += l.paramOffset();
  }
  shared_offset_ = offset;
  for (int i = 0; i < shared_count_; ++i) vars_.push_back(first.variables()[first.paramOffset() + i]);
}

int SharedParameterProblem::jointIndex(int k, int i) const {
  const int own = trials_[k]->layout().paramOffset();
  return i < own ? own_offset_[k] + i : shared_offset_ + (i - own);
}

Eigen::VectorXd SharedParameterProblem::trialVector(int k, const Eigen::VectorXd& p) const {
  const int N = trials_[k]->layout().size();
  Eigen::VectorXd out(N);
  for (int i = 0; i < N; ++i) out[i] = p[jointIndex(k, i)];
  return out;
}

Eigen::VectorXd SharedParameterProblem::jointVector(const std::vector<Eigen::VectorXd>& pk) const {
  Eigen::VectorXd p(size());
  for (int k = int(trials_.size()) - 1; k >= 0; --k)  // the shared block from trial 1
    for (int i = 0; i < pk[k].size(); ++i) p[jointIndex(k, i)] = pk[k][i];
  return p;
}

void SharedParameterProblem::residuals(const Eigen::VectorXd& p, Eigen::VectorXd& r) const {
  std::vector<Eigen::VectorXd> rk(trials_.size());
  for (size_t k = 0; k < trials_.size(); ++k) trials_[k]->residuals(trialVector(int(k), p), rk[k]);
  stack(rk, r);
}

void SharedParameterProblem::normalEquations(const Eigen::VectorXd& p, Eigen::VectorXd& r, Eigen::MatrixXd& H,
                                             Eigen::VectorXd& g) const {
  const int N = size();
  H.setZero(N, N);
  g.setZero(N);
  std::vector<Eigen::VectorXd> rk(trials_.size());
  for (size_t k = 0; k < trials_.size(); ++k) {
    Eigen::MatrixXd Hk;
    Eigen::VectorXd gk;
    trials_[k]->normalEquations(trialVector(int(k), p), rk[k], Hk, gk);
    std::vector<int> idx(size_t(gk.size()));
    for (int i = 0; i < gk.size(); ++i) idx[size_t(i)] = jointIndex(int(k), i);
    for (int j = 0; j < gk.size(); ++j) {
      g[idx[j]] += gk[j];
      for (int i = 0; i < gk.size(); ++i) H(idx[i], idx[j]) += Hk(i, j);
    }
  }
  stack(rk, r);
}

double SharedParameterProblem::markerRmsMm(const Eigen::VectorXd& r) const {
  double sum = 0.0;
  long count = 0, row = 0;
  for (const ReaProblem* t : trials_) {
    addMarkerSquares(*t, r, row, sum, count);
    row += t->numResiduals();
  }
  return count ? 1000.0 * std::sqrt(sum / count) : 0.0;
}

// ------------------------------------------------------------------------------ the solve

namespace {

/// The variables Ceres works on: z = value / scale, or log(value) for logarithmic ones.
class VariableMap {
 public:
  explicit VariableMap(const std::vector<DesignVariable>& vars) : vars_(vars) {
    for (const DesignVariable& v : vars_)
      if (v.logarithmic && !(v.lower > 0.0 && v.initial > 0.0))
        throw std::invalid_argument("design variable '" + v.name +
                                    "': a logarithmic variable needs a positive lower bound and initial value");
  }
  double toZ(int i, double p) const { return vars_[i].logarithmic ? std::log(p) : p / vars_[i].scale; }
  double toP(int i, double z) const { return vars_[i].logarithmic ? std::exp(z) : z * vars_[i].scale; }
  /// dp/dz at z.
  double slope(int i, double z) const { return vars_[i].logarithmic ? std::exp(z) : vars_[i].scale; }
  bool hasLower(int i) const { return vars_[i].lower > -1e299; }
  bool hasUpper(int i) const { return vars_[i].upper < 1e299; }
  double lowerZ(int i) const { return hasLower(i) ? toZ(i, vars_[i].lower) : -1e300; }
  double upperZ(int i) const { return hasUpper(i) ? toZ(i, vars_[i].upper) : 1e300; }
  Eigen::VectorXd toP(const Eigen::VectorXd& z) const {
    Eigen::VectorXd p(z.size());
    for (int i = 0; i < int(z.size()); ++i) p[i] = toP(i, z[i]);
    return p;
  }
  Eigen::VectorXd slopes(const Eigen::VectorXd& z) const {
    Eigen::VectorXd d(z.size());
    for (int i = 0; i < int(z.size()); ++i) d[i] = slope(i, z[i]);
    return d;
  }

 private:
  const std::vector<DesignVariable>& vars_;
};

class CompressedCost : public ceres::CostFunction {
 public:
  CompressedCost(const LeastSquares& problem, const VariableMap& map, SolveSummary& stats)
      : problem_(problem), map_(map), stats_(stats) {
    const int N = problem.size();
    set_num_residuals(N + 1);
    mutable_parameter_block_sizes()->push_back(N);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const int N = problem_.size();
    const Eigen::Map<const Eigen::VectorXd> z(parameters[0], N);
    const Eigen::VectorXd p = map_.toP(z);
    Eigen::Map<Eigen::VectorXd> out(residuals, N + 1);
    Eigen::VectorXd r;
    try {
      if (!jacobians || !jacobians[0]) {
        problem_.residuals(p, r);
        out.setZero();
        out[N] = r.norm();
        return std::isfinite(out[N]);
      }
      const auto start = std::chrono::steady_clock::now();
      Eigen::MatrixXd H;
      Eigen::VectorXd g;
      problem_.normalEquations(p, r, H, g);
      // Gauss-Newton in z: J_z = J diag(dp/dz) (the curvature of p(z) is second order).
      const Eigen::VectorXd d = map_.slopes(z);
      const Eigen::MatrixXd Hz = d.asDiagonal() * H * d.asDiagonal();
      const Eigen::VectorXd gz = d.cwiseProduct(g);
      last_active = countActiveBounds(parameters[0], gz);
      Eigen::MatrixXd U;
      Eigen::VectorXd rt;
      if (!factor(Hz, gz, r.squaredNorm(), U, rt)) return false;
      out.head(N) = rt;
      out[N] = std::sqrt(std::max(0.0, r.squaredNorm() - rt.squaredNorm()));
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J(jacobians[0], N + 1, N);
      J.topRows(N) = U;
      J.row(N).setZero();
      stats_.jacobian_time_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      ++stats_.jacobian_evaluations;
      last_rms_mm = problem_.markerRmsMm(r);
      return out.allFinite() && J.allFinite();
    } catch (const DivergenceError&) {
      return false;  // Ceres rejects the step and shrinks the trust region
    }
  }

  mutable double last_rms_mm = 0.0;
  mutable int last_active = 0;

 private:
  /// Variables on a bound whose gradient points out of the box (progress output). Ceres
  /// computes each step as if unbounded and projects it on the box, so with many of them (the
  /// walking cycle: about 40 of 146 Mod 4 parameters) the decrease a step achieves stays below
  /// the decrease its model predicted (rho ~0.2) and the trust region shrinks at successful
  /// iterations. Removing them from the step (rows and columns of H zeroed) was tried: the
  /// active set changes from step to step and the walking cycle ended at a higher cost.
  int countActiveBounds(const double* z, const Eigen::VectorXd& g) const {
    int active = 0;
    for (int i = 0; i < int(g.size()); ++i) {
      const double tol = 1e-12 * std::max(1.0, std::abs(z[i]));
      if ((z[i] <= map_.lowerZ(i) + tol && g[i] > 0.0) || (z[i] >= map_.upperZ(i) - tol && g[i] < 0.0)) ++active;
    }
    return active;
  }

  /// H + ρ diag(H) = Uᵀ U with the smallest ridge ρ (from 1e-10 of each diagonal entry up)
  /// that factors and keeps ‖r̃‖ ≤ ‖r‖ (r̃ = U⁻ᵀ g). H is singular to rounding in directions the
  /// markers barely see (a talus inertia, near-collinear curve terms); unregularized, r̃ in those
  /// directions is rounding noise that corrupts the cost Ceres compares steps with. A column
  /// with no effect at all gets a unit diagonal (its g is 0).
  bool factor(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, double r2, Eigen::MatrixXd& U,
              Eigen::VectorXd& rt) const {
    for (double ridge : {1e-10, 1e-8, 1e-6, 1e-4, 1e-2, 1.0}) {
      Eigen::MatrixXd A = H;
      for (int i = 0; i < A.rows(); ++i) A(i, i) = H(i, i) > 0.0 ? H(i, i) * (1.0 + ridge) : 1.0;
      Eigen::LLT<Eigen::MatrixXd> llt(A);
      if (llt.info() != Eigen::Success) continue;
      U = llt.matrixU();
      rt = U.transpose().triangularView<Eigen::Lower>().solve(g);
      // ‖r̃‖² equals ‖r‖² up to rounding when the model explains all of r (noise-free data).
      if (!U.allFinite() || !rt.allFinite() || rt.squaredNorm() > r2 * (1.0 + 1e-9) + 1e-300) continue;
      stats_.ridge = std::max(stats_.ridge, ridge);
      return true;
    }
    return false;
  }

  const LeastSquares& problem_;
  const VariableMap& map_;
  SolveSummary& stats_;
};

class Progress : public ceres::IterationCallback {
 public:
  Progress(const CompressedCost& cost, const SolveOptions& options, SolveSummary& summary)
      : cost_(cost), options_(options), summary_(summary) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    summary_.costs.push_back(s.cost);
    if (options_.progress)
      std::fprintf(stderr,
                   "  %s: iter %3d of %d  cost %.6e  marker RMS %8.3f mm  |step| %.2e  radius %.1e  %s  at bounds %3d  "
                   "rho %6.3f  %6.2f s%s\n",
                   options_.stage.c_str(), s.iteration, options_.max_iterations, s.cost, cost_.last_rms_mm, s.step_norm,
                   s.trust_region_radius, s.step_is_successful ? "ok  " : "back", cost_.last_active,
                   s.relative_decrease, s.cumulative_time_in_seconds, timeLeft(s).c_str());
    if (projectedToEndAbove(summary_.costs, options_.abandon_above)) {
      summary_.abandoned = true;
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    return ceres::SOLVER_CONTINUE;
  }

 private:
  /// The time left at the mean pace so far: until the cap, or sooner where the cost's recent
  /// relative fall, if it keeps shrinking as it has, reaches the function tolerance.
  std::string timeLeft(const ceres::IterationSummary& s) const {
    if (s.iteration < 2) return "";
    const double pace = s.cumulative_time_in_seconds / s.iteration;
    int left = options_.max_iterations - s.iteration;
    const std::vector<double>& c = summary_.costs;
    const size_t n = c.size();
    if (n >= 3 && c[n - 1] > 0.0 && c[n - 2] > c[n - 1] && c[n - 3] > c[n - 2]) {
      const double now = (c[n - 2] - c[n - 1]) / c[n - 1], before = (c[n - 3] - c[n - 2]) / c[n - 2];
      const double shrink = now / before;  // the fall's ratio per iteration
      if (shrink < 1.0 && now > options_.function_tolerance && shrink > 0.0)
        left = std::min(left, int(std::ceil(std::log(options_.function_tolerance / now) / std::log(shrink))));
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, ", about %.0f s left", std::max(0, left) * pace);
    return buf;
  }

  const CompressedCost& cost_;
  const SolveOptions& options_;
  SolveSummary& summary_;
};

}  // namespace

SolveSummary solve(const LeastSquares& problem, const Eigen::VectorXd& p0, const SolveOptions& options) {
  const std::vector<DesignVariable>& vars = problem.variables();
  const int N = problem.size();
  SolveSummary summary;
  Eigen::VectorXd check;
  problem.residuals(p0, check);  // a loop that diverges at the start is an error, not a step
  const VariableMap map(vars);
  Eigen::VectorXd z(N);
  for (int i = 0; i < N; ++i) z[i] = map.toZ(i, p0[i]);
  auto* cost = new CompressedCost(problem, map, summary);
  ceres::Problem ceres_problem;
  ceres_problem.AddResidualBlock(cost, nullptr, z.data());
  for (int i = 0; i < N; ++i) {
    if (map.hasLower(i)) ceres_problem.SetParameterLowerBound(z.data(), i, map.lowerZ(i));
    if (map.hasUpper(i)) ceres_problem.SetParameterUpperBound(z.data(), i, map.upperZ(i));
  }

  ceres::Solver::Options o;
  o.minimizer_type = ceres::TRUST_REGION;
  o.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  o.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  o.max_num_iterations = options.max_iterations;
  o.function_tolerance = options.function_tolerance;
  o.gradient_tolerance = options.gradient_tolerance;
  o.parameter_tolerance = options.parameter_tolerance;
  // With bounds Ceres follows each trust-region step by a projected line search that asks for
  // the Jacobian again (about two normal-equation evaluations per iteration); without it the
  // step is only projected onto the bounds: half the cost per iteration, less progress per
  // iteration on some problems (README, the REA's solve).
  if (!options.projected_line_search) o.max_num_line_search_step_size_iterations = 0;
  o.use_nonmonotonic_steps = options.nonmonotonic_steps;
  o.num_threads = options.threads;
  o.minimizer_progress_to_stdout = false;
  o.logging_type = ceres::SILENT;
  Progress progress(*cost, options, summary);
  summary.max_iterations = options.max_iterations;
  o.callbacks.push_back(&progress);
  ceres::Solver::Summary s;
  const auto start = std::chrono::steady_clock::now();
  ceres::Solve(o, &ceres_problem, &s);
  summary.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.solution = map.toP(z);
  // exp(log(x)) may differ from x in the last bit: the bounds hold exactly.
  for (int i = 0; i < N; ++i) summary.solution[i] = std::clamp(summary.solution[i], vars[i].lower, vars[i].upper);
  summary.iterations = int(s.iterations.size()) - 1;
  summary.termination = std::string(ceres::TerminationTypeToString(s.termination_type)) + ": " + s.message;
  if (summary.abandoned) {
    char line[160];
    std::snprintf(line, sizeof line, "ABANDONED: at cost %.6g, projected to end above the %.6g to beat", s.final_cost,
                  options.abandon_above);
    summary.termination = line;
  }
  summary.usable = s.IsSolutionUsable();
  summary.initial_cost = s.initial_cost;
  summary.final_cost = s.final_cost;
  return summary;
}

}  // namespace rea::elim
