#include "rea/rea/estimated_loads.hpp"

#include <algorithm>
#include <cmath>

namespace rea::rea {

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
    if (a.allFinite() && b.allFinite()) p = (1 - w) * a + w * b;
    else if (a.allFinite()) p = a;
    else if (b.allFinite()) p = b;
    else continue;
    p.y() = s.floor_height;
    out.push_back(p);
  }
}

void buildWrenchBasis(const EstimatedContacts& ec, EstimateState::Stance& st) {
  int active = 0;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < st.points.size(); ++k)
    if (st.active[k]) c += st.points[k], ++active;
  if (active == 0) {
    st.X.resize(6, 0);
    return;
  }
  c /= active;
  st.X.resize(6, active + 3);
  auto column = [](const Eigen::Vector3d& p, const Eigen::Vector3d& f) {
    Vec6<double> w;
    w << p.cross(f), f;
    return w;
  };
  int col = 0;
  for (size_t k = 0; k < st.points.size(); ++k)
    if (st.active[k]) st.X.col(col++) = column(st.points[k], Eigen::Vector3d::UnitY());
  st.X.col(col++) = column(c, Eigen::Vector3d::UnitX());
  st.X.col(col++) = column(c, Eigen::Vector3d::UnitZ());
  Vec6<double> free_moment;
  free_moment << ec.free_moment_arm * Eigen::Vector3d::UnitY(), Eigen::Vector3d::Zero();
  st.X.col(col) = free_moment;
}

void prepareEstimates(const EstimatedContacts& ec, double t, EstimateState& state) {
  state.stances.resize(ec.stances.size());
  state.any = false;
  for (int k = 0; k < int(ec.stances.size()); ++k) {
    EstimateState::Stance& st = state.stances[size_t(k)];
    st.alpha = ec.activation(k, t);
    if (st.alpha > 0.0) ec.supportPoints(k, t, st.points);
    else st.points.clear();
    st.active.assign(st.points.size(), 1);
    buildWrenchBasis(ec, st);
    if (st.alpha > 0.0 && st.X.cols() > 0) state.any = true;
  }
}

Vec6<double> estimatedWrench(const EstimatedContacts& ec, const EstimateState::Stance& st,
                             const Mat6<double>& St, const Vec6<double>& y, Eigen::VectorXd* u) {
  if (st.alpha <= 0.0 || st.X.cols() == 0) {
    if (u) u->resize(0);
    return Vec6<double>::Zero();
  }
  const double s2 = ec.scale() * ec.scale();
  const Eigen::VectorXd coords = (st.alpha * s2) * (st.X.transpose() * (St.transpose() * y));
  if (u) *u = coords;
  return st.X * coords;
}

ContactLoad contactLoadOf(const Vec6<double>& wrench, double floor_height,
                          const Eigen::Vector3d& fallback) {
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

}  // namespace rea::rea
