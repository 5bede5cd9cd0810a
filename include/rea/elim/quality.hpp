// How good a result is, said plainly: whether the solve converged and why it stopped (in words),
// which design variables sit on a bound, which joint angles leave the model's limits and for how
// long, and the largest accelerations — a motion no body makes is flagged, not reported as a
// result without comment. summary.json (`quality`, `solve`), the report and the log carry them.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "rea/model/model.hpp"
#include "rea/elim/layout.hpp"
#include "rea/elim/problem.hpp"

namespace rea::elim {

/// A Ceres termination in words, with whether it converged: "converged: the cost changed by less
/// than 1e-06 of itself", "not converged: the iteration cap (200) was reached while the cost still
/// fell 0.4 % per iteration", ...
struct StopReason {
  bool converged = false;
  std::string words;
};
StopReason stopReason(const SolveSummary& summary, const SolveOptions& options);

/// Whether a solve whose cost after each iteration is `costs` will end above `bar`, falling as it
/// has. Levenberg–Marquardt converges linearly near an optimum: over the last two spans of four
/// iterations the fall shrank by q, so about d q / (1 - q) is left (exact for a geometric fall);
/// it is projected above when its cost minus three times that is. A fall that stalled over both
/// spans projects no more; one that is not slowing down projects nothing (false).
bool projectedToEndAbove(const std::vector<double>& costs, double bar);

/// Design variables at (within 1e-9 of the bound's scale) one of their bounds.
std::vector<std::string> variablesOnBounds(const std::vector<DesignVariable>& vars, const Eigen::VectorXd& p);

/// One coordinate's stretch beyond its limit.
struct LimitExcursion {
  std::string coordinate;
  bool revolute = true;               ///< degrees; else m
  double limit = 0.0;                 ///< the limit passed (deg or m)
  double worst_beyond = 0.0;          ///< how far beyond at most (deg or m)
  double start_s = 0.0, end_s = 0.0;  ///< trial time of its first and last frame beyond
  int frames = 0;
};

/// A coordinate's largest |q̈| over the frames.
struct AccelerationPeak {
  std::string coordinate;
  bool revolute = true;  ///< rad/s²; else m/s²
  double value = 0.0;    ///< signed
  double time_s = 0.0;
  bool implausible = false;
};

/// Plausibility limits: joint accelerations no human segment reaches in gait (impact peaks of a
/// running foot stay below ~1000 rad/s²) and pelvis accelerations beyond ~10 g.
struct PlausibilityLimits {
  double rotational_rad_s2 = 2000.0;
  double translational_m_s2 = 100.0;
  double limit_tolerance_deg = 0.5;  ///< excursions smaller than this are not flagged
};

struct QualityFlags {
  std::vector<LimitExcursion> beyond_limits;
  std::vector<AccelerationPeak> largest_accelerations;  ///< the three largest rotational, and every implausible one
  std::vector<std::string> flags;                       ///< one line each, for the log and the report
};

/// Flags of a motion: `q` and `qdd` frames × the model's coordinates (full), at `times` (trial s).
QualityFlags qualityOf(const model::Model& model, const Eigen::VectorXd& times, const Eigen::MatrixXd& q,
                       const Eigen::MatrixXd& qdd, const PlausibilityLimits& limits = {});

}  // namespace rea::elim
