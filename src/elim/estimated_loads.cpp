#include "rea/elim/estimated_loads.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/QR>

namespace rea::elim {

double EstimatedContacts::activation(int k, double t) const {
  const EstimatedStance& s = stances[size_t(k)];
  if (t < s.start || t > s.end || (s.ramp_in && t == s.start) || (s.ramp_out && t == s.end)) return 0.0;
  const double r = std::min(ramp_s, 0.5 * (s.end - s.start));
  if (r <= 0.0) return 1.0;
  const double in = s.ramp_in ? (t - s.start) / r : 1.0, out = s.ramp_out ? (s.end - t) / r : 1.0;
  const double x = std::min({1.0, in, out});
  return x * x * (3.0 - 2.0 * x);  // smoothstep: the load and its rate start from zero
}

void EstimatedContacts::supportPoints(int k, double t, std::vector<Eigen::Vector3d>& out) const {
  out.clear();
  const EstimatedStance& s = stances[size_t(k)];
  const int frames = int(times.size());
  if (frames == 0) return;
  int i = int(std::upper_bound(times.data(), times.data() + frames, t) - times.data()) - 1;
  i = std::clamp(i, 0, std::max(0, frames - 2));
  const int j = std::min(i + 1, frames - 1);
  const double w = j > i ? std::clamp((t - times[i]) / (times[j] - times[i]), 0.0, 1.0) : 0.0;
  for (int c : s.columns) {
    const Eigen::Vector3d a = markers[size_t(i)].col(c), b = markers[size_t(j)].col(c);
    Eigen::Vector3d p;
    if (a.allFinite() && b.allFinite())
      p = (1 - w) * a + w * b;
    else if (a.allFinite())
      p = a;
    else if (b.allFinite())
      p = b;
    else
      continue;
    p.y() = s.floor_height;
    out.push_back(p);
  }
}

namespace {

/// The world wrench of a unit force along `f` at point p: [p × f; f].
Vec6<double> forceWrench(const Eigen::Vector3d& p, const Eigen::Vector3d& f) {
  Vec6<double> w;
  w << p.cross(f), f;
  return w;
}

}  // namespace

void prepareEstimates(const EstimatedContacts& ec, double t, EstimateState& state) {
  state.stances.resize(ec.stances.size());
  state.any = false;
  for (int k = 0; k < int(ec.stances.size()); ++k) {
    EstimateState::Stance& st = state.stances[size_t(k)];
    st.alpha = ec.activation(k, t);
    if (st.alpha > 0.0)
      ec.supportPoints(k, t, st.points);
    else
      st.points.clear();
    const int np = int(st.points.size());
    st.Xall.resize(6, np == 0 ? 0 : np + 6);
    if (np > 0) {
      Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
      for (const Eigen::Vector3d& p : st.points) centroid += p;
      centroid /= double(np);
      for (int i = 0; i < np; ++i) st.Xall.col(i) = forceWrench(st.points[size_t(i)], Eigen::Vector3d::UnitY());
      // Horizontal force at the centroid and the free moment, each either way (two columns of
      // opposite sign: at most one carries load, and the split is as smooth as a free variable).
      Vec6<double> moment;
      moment << ec.free_moment_arm * Eigen::Vector3d::UnitY(), Eigen::Vector3d::Zero();
      const Vec6<double> signed_columns[3] = {forceWrench(centroid, Eigen::Vector3d::UnitX()),
                                              forceWrench(centroid, Eigen::Vector3d::UnitZ()), moment};
      for (int j = 0; j < 3; ++j) {
        st.Xall.col(np + 2 * j) = signed_columns[j];
        st.Xall.col(np + 2 * j + 1) = -signed_columns[j];
      }
    }
    st.free.assign(size_t(st.Xall.cols()), 0);
    selectFreeEdges(st);
    if (st.alpha > 0.0 && st.Xall.cols() > 0) state.any = true;
  }
  state.frozen = false;
  const int sample = ec.schedule.nearest(t);
  if (sample < 0 || ec.schedule.free[size_t(sample)].size() != state.stances.size()) return;
  for (size_t k = 0; k < state.stances.size(); ++k)
    if (ec.schedule.free[size_t(sample)][k].size() != state.stances[k].free.size()) return;  // a marker gap
  for (size_t k = 0; k < state.stances.size(); ++k) {
    state.stances[k].free = ec.schedule.free[size_t(sample)][k];
    selectFreeEdges(state.stances[k]);
  }
  state.frozen = true;
}

int EdgeSchedule::nearest(double t) const {
  if (times.empty()) return -1;
  const auto it = std::lower_bound(times.begin(), times.end(), t);
  if (it == times.end()) return int(times.size()) - 1;
  if (it != times.begin() && t - *(it - 1) < *it - t) return int(it - times.begin()) - 1;
  return int(it - times.begin());
}

int EdgeSchedule::differences(const EdgeSchedule& other) const {
  if (times != other.times) return int(std::max(times.size(), other.times.size()));
  int n = 0;
  for (size_t i = 0; i < times.size(); ++i) n += free[i] != other.free[i] ? 1 : 0;
  return n;
}

void selectFreeEdges(EstimateState::Stance& st) {
  int m = 0;
  for (char f : st.free) m += f ? 1 : 0;
  st.X.resize(6, m);
  int col = 0;
  for (int j = 0; j < int(st.free.size()); ++j)
    if (st.free[size_t(j)]) st.X.col(col++) = st.Xall.col(j);
}

Eigen::VectorXd nonNegativeLeastSquares(const Eigen::MatrixXd& E, const Eigen::VectorXd& f,
                                        std::vector<char>& passive) {
  const int n = int(E.cols());
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  passive.assign(size_t(n), 0);
  const double tol = 1e-13 * std::max(1e-300, E.norm() * f.norm());
  // The unconstrained least-squares solution on the passive set (zero elsewhere).
  auto solvePassive = [&]() {
    std::vector<int> idx;
    for (int j = 0; j < n; ++j)
      if (passive[size_t(j)]) idx.push_back(j);
    Eigen::MatrixXd Ep(E.rows(), idx.size());
    for (size_t k = 0; k < idx.size(); ++k) Ep.col(Eigen::Index(k)) = E.col(idx[k]);
    const Eigen::VectorXd zp = Ep.colPivHouseholderQr().solve(f);
    Eigen::VectorXd z = Eigen::VectorXd::Zero(n);
    for (size_t k = 0; k < idx.size(); ++k) z[idx[k]] = zp[Eigen::Index(k)];
    return z;
  };
  for (int outer = 0; outer < 3 * n + 3; ++outer) {
    const Eigen::VectorXd w = E.transpose() * (f - E * x);
    int t = -1;
    double best = tol;
    for (int j = 0; j < n; ++j)
      if (!passive[size_t(j)] && w[j] > best) best = w[j], t = j;
    if (t < 0) break;
    passive[size_t(t)] = 1;
    for (int inner = 0; inner <= n; ++inner) {
      const Eigen::VectorXd z = solvePassive();
      double alpha = std::numeric_limits<double>::infinity();
      int blocking = -1;
      for (int j = 0; j < n; ++j)
        if (passive[size_t(j)] && z[j] <= 0.0 && x[j] / (x[j] - z[j]) < alpha)
          alpha = x[j] / (x[j] - z[j]), blocking = j;
      if (blocking < 0) {
        x = z;
        break;
      }
      // Step to the first bound on the way to z, and move every variable now at 0 out.
      x += alpha * (z - x);
      const double floor = 1e-12 * x.cwiseAbs().maxCoeff();
      x[blocking] = 0.0;
      for (int j = 0; j < n; ++j)
        if (passive[size_t(j)] && x[j] <= floor) passive[size_t(j)] = 0, x[j] = 0.0;
    }
  }
  return x;
}

void chooseFreeEdges(const EstimatedContacts& ec, const Mat6<double>& St, const Eigen::Matrix<double, 6, 6>& L,
                     const Vec6<double>& r, EstimateState& state) {
  int m = 0;
  for (const EstimateState::Stance& st : state.stances)
    if (st.alpha > 0.0) m += int(st.Xall.cols());
  // min |L⁻¹ (r − C c)|² + Σ |c|² / (α s²) over c ≥ 0: Eq. 1e with δq̈ eliminated.
  Eigen::MatrixXd E = Eigen::MatrixXd::Zero(6 + m, m);
  Eigen::VectorXd f = Eigen::VectorXd::Zero(6 + m);
  const auto lower = L.triangularView<Eigen::Lower>();
  f.head<6>() = lower.solve(r);
  int col = 0;
  for (const EstimateState::Stance& st : state.stances) {
    if (st.alpha <= 0.0) continue;
    const int k = int(st.Xall.cols());
    E.block(0, col, 6, k) = lower.solve(Eigen::MatrixXd(St * st.Xall));
    E.block(6 + col, col, k, k).diagonal().setConstant(1.0 / (std::sqrt(st.alpha) * ec.scale()));
    col += k;
  }
  std::vector<char> passive;
  nonNegativeLeastSquares(E, f, passive);
  col = 0;
  for (EstimateState::Stance& st : state.stances) {
    if (st.alpha <= 0.0) continue;
    for (int j = 0; j < int(st.Xall.cols()); ++j) st.free[size_t(j)] = passive[size_t(col + j)];
    col += int(st.Xall.cols());
    selectFreeEdges(st);
  }
}

Vec6<double> estimatedWrench(const EstimatedContacts& ec, const EstimateState::Stance& st, const Mat6<double>& St,
                             const Vec6<double>& y, Eigen::VectorXd* c) {
  if (st.alpha <= 0.0 || st.X.cols() == 0) {
    if (c) c->resize(0);
    return Vec6<double>::Zero();
  }
  const double s2 = ec.scale() * ec.scale();
  const Eigen::VectorXd coords = (st.alpha * s2) * (st.X.transpose() * (St.transpose() * y));
  if (c) *c = coords;
  return st.X * coords;
}

ContactLoad contactLoadOf(const Vec6<double>& wrench, double floor_height, const Eigen::Vector3d& fallback) {
  ContactLoad out;
  const Eigen::Vector3d m = wrench.head<3>(), f = wrench.tail<3>();
  out.force = f;
  const double h = floor_height;
  if (!(std::abs(f.y()) > 1e-9)) {
    out.cop = Eigen::Vector3d(fallback.x(), h, fallback.z());
    out.free_moment = m.y() - (out.cop.cross(f)).y();
    return out;
  }
  // m = p × f + τ ŷ with p = (px, h, pz) on the floor.
  const double pz = (h * f.z() - m.x()) / f.y();
  const double px = (m.z() + h * f.x()) / f.y();
  out.cop = Eigen::Vector3d(px, h, pz);
  out.free_moment = m.y() - (pz * f.x() - px * f.z());
  return out;
}

}  // namespace rea::elim
