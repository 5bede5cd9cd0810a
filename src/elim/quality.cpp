#include "rea/elim/quality.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rea::elim {

namespace {

std::string fmt(const char* f, double a, double b = 0, double c = 0) {
  char buf[400];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

bool startsWith(const std::string& s, const char* p) { return s.rfind(p, 0) == 0; }
bool contains(const std::string& s, const char* p) { return s.find(p) != std::string::npos; }

/// The relative cost decrease per iteration over the last few successful iterations.
double recentDecrease(const std::vector<double>& costs) {
  const int n = int(costs.size());
  if (n < 2) return 0.0;
  const int k = std::min(n - 1, 5);
  const double a = costs[size_t(n - 1 - k)], b = costs[size_t(n - 1)];
  if (!(a > 0.0)) return 0.0;
  return 1.0 - std::pow(std::max(b, 0.0) / a, 1.0 / k);
}

}  // namespace

bool projectedToEndAbove(const std::vector<double>& c, double bar) {
  constexpr size_t kSpan = 4;
  if (!std::isfinite(bar) || c.size() < 2 * kSpan + 1) return false;
  const size_t k = c.size() - 1;
  const double now = c[k], d_before = c[k - 2 * kSpan] - c[k - kSpan], d_now = c[k - kSpan] - now;
  if (!(now > bar)) return false;
  if (d_now <= 0.0) return d_before <= 0.0;
  if (d_before <= 0.0 || d_now >= d_before) return false;
  const double q = d_now / d_before, left = d_now * q / (1.0 - q);
  return now - 3.0 * left > bar;
}

StopReason stopReason(const SolveSummary& s, const SolveOptions& o) {
  StopReason r;
  const std::string& t = s.termination;
  if (startsWith(t, "CONVERGENCE")) {
    r.converged = true;
    if (contains(t, "Function tolerance"))
      r.words = fmt("converged: the cost changed by less than %g of itself in an iteration", o.function_tolerance);
    else if (contains(t, "Parameter tolerance"))
      r.words = fmt("converged: the step was below %g of the variables", o.parameter_tolerance);
    else if (contains(t, "Gradient tolerance"))
      r.words = fmt("converged: the gradient fell below %g", o.gradient_tolerance);
    else
      r.words = "converged: " + t;
  } else if (startsWith(t, "NO_CONVERGENCE")) {
    r.words = "not converged: the iteration cap (" + std::to_string(s.max_iterations) +
              ") was reached while the cost still fell " + fmt("%.2g", 100.0 * recentDecrease(s.costs)) +
              " % per iteration (raise rea.solver.max_iterations)";
  } else if (startsWith(t, "USER_SUCCESS")) {
    r.converged = true;
    r.words = "converged: " + t;
  } else {
    r.words = "failed: " + t;
  }
  if (s.iterations == 0 && s.max_iterations == 0) {
    r.converged = false;
    r.words = "not run: rea.solver.max_iterations is 0 (the result is the initial point)";
  }
  return r;
}

std::vector<std::string> variablesOnBounds(const std::vector<DesignVariable>& vars, const Eigen::VectorXd& p) {
  std::vector<std::string> out;
  for (size_t i = 0; i < vars.size() && Eigen::Index(i) < p.size(); ++i) {
    const DesignVariable& v = vars[i];
    const double tol = 1e-9 * std::max(std::abs(v.scale), 1e-12);
    if ((v.lower > -1e299 && p[Eigen::Index(i)] <= v.lower + tol) ||
        (v.upper < 1e299 && p[Eigen::Index(i)] >= v.upper - tol))
      out.push_back(v.name);
  }
  return out;
}

QualityFlags qualityOf(const model::Model& model, const Eigen::VectorXd& times, const Eigen::MatrixXd& q,
                       const Eigen::MatrixXd& qdd, const PlausibilityLimits& limits) {
  QualityFlags out;
  const double deg = 180.0 / M_PI;
  for (int j = 6; j < model.nv(); ++j) {  // the pelvis's six place the body in the lab
    const model::Joint& joint = model.joints[size_t(j)];
    const bool revolute = joint.type == model::JointType::Revolute;
    const double unit = revolute ? deg : 1.0, tol = revolute ? limits.limit_tolerance_deg : 1e-3;
    LimitExcursion e;
    e.coordinate = joint.name;
    e.revolute = revolute;
    for (int f = 0; f < q.rows(); ++f) {
      const double above = (q(f, j) - joint.upper) * unit, below = (joint.lower - q(f, j)) * unit;
      const double beyond = std::max(above, below);
      if (!(beyond > tol)) continue;
      if (e.frames == 0) e.start_s = times[f], e.limit = (above > below ? joint.upper : joint.lower) * unit;
      e.end_s = times[f];
      ++e.frames;
      e.worst_beyond = std::max(e.worst_beyond, beyond);
    }
    if (e.frames == 0) continue;
    out.beyond_limits.push_back(e);
    char line[400];
    std::snprintf(line, sizeof line, "%s beyond its limit (%.*f %s) by up to %.*f %s, %.3f-%.3f s (%d frames)",
                  e.coordinate.c_str(), revolute ? 1 : 3, e.limit, revolute ? "deg" : "m", revolute ? 1 : 3,
                  e.worst_beyond, revolute ? "deg" : "m", e.start_s, e.end_s, e.frames);
    out.flags.push_back(line);
  }
  std::vector<AccelerationPeak> peaks;
  for (int j = 0; j < model.nv() && j < qdd.cols(); ++j) {
    const bool revolute = model.joints[size_t(j)].type == model::JointType::Revolute;
    AccelerationPeak p;
    p.coordinate = model.joints[size_t(j)].name;
    p.revolute = revolute;
    for (int f = 0; f < qdd.rows(); ++f)
      if (std::abs(qdd(f, j)) > std::abs(p.value)) p.value = qdd(f, j), p.time_s = times[f];
    p.implausible = std::abs(p.value) > (revolute ? limits.rotational_rad_s2 : limits.translational_m_s2);
    peaks.push_back(p);
  }
  std::vector<AccelerationPeak> rotational;
  for (const AccelerationPeak& p : peaks)
    if (p.revolute) rotational.push_back(p);
  std::sort(rotational.begin(), rotational.end(),
            [](const AccelerationPeak& a, const AccelerationPeak& b) { return std::abs(a.value) > std::abs(b.value); });
  for (size_t k = 0; k < rotational.size() && k < 3; ++k) out.largest_accelerations.push_back(rotational[k]);
  for (const AccelerationPeak& p : peaks) {
    if (!p.implausible) continue;
    if (std::none_of(out.largest_accelerations.begin(), out.largest_accelerations.end(),
                     [&](const AccelerationPeak& a) { return a.coordinate == p.coordinate; }))
      out.largest_accelerations.push_back(p);
    char line[300];
    std::snprintf(line, sizeof line, "%s accelerates at %.0f %s at %.3f s, beyond what a body does (%.0f)",
                  p.coordinate.c_str(), p.value, p.revolute ? "rad/s^2" : "m/s^2", p.time_s,
                  p.revolute ? limits.rotational_rad_s2 : limits.translational_m_s2);
    out.flags.push_back(line);
  }
  return out;
}

}  // namespace rea::elim
