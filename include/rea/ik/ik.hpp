// Inverse kinematics: per-frame weighted least squares of model markers against measured
// markers (Ceres, analytic point Jacobians from the dynamics core), warm-started from the
// previous frame, optional joint limits, coupled coordinates solved in reduced form. Also the
// best-case error of a marker cluster fitted as an isolated free rigid body (Söderkvist & Wedin
// 1993), the reference for foot tracking (paper: REA hindfoot within 1 mm of it).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "rea/dynamics/coupling.hpp"
#include "rea/dynamics/data.hpp"
#include "rea/model/marker_set.hpp"
#include "rea/model/model.hpp"
#include "rea/trial/rigid_fit.hpp"

namespace rea::prep {

/// Marker weights: a marker's own weight, else its group's, else the default.
struct MarkerWeights {
  double default_weight = 1.0;
  std::map<std::string, double> groups;
  std::map<std::string, double> markers;

  double of(const model::MarkerDef& m) const;
};

struct IkOptions {
  bool joint_limits = true;
  int max_iterations = 200;
  // 1e-9 relative: below any marker's measurement error by orders of magnitude; 1e-12 spent
  // about a third of the iterations on real data's (non-zero residual, linearly converging)
  // last digits (bench/bench_ik.cpp).
  double function_tolerance = 1e-9;
  double gradient_tolerance = 1e-12;
  double parameter_tolerance = 1e-9;
};

/// One model marker tied to a column of the measured marker table.
struct IkMarker {
  std::string name;
  std::string group;
  int trial_index = -1;  // column in the measured frame
  int body = -1;         // dynamics body index (-1: world)
  Vec3<double> offset;   // in the body frame
  double weight = 1.0;
};

struct IkFrameResult {
  std::vector<double> errors;  // per IkMarker, m; NaN where the marker is missing
  double weighted_cost = 0.0;  // ½ Σ w |e|²
  int iterations = 0;
  bool converged = false;
};

class FrameIk {
 public:
  /// Binds the marker set to the measured names (markers not in `trial_names`, static-only
  /// markers and zero-weight markers are not tracked). Throws ModelError if fewer than three
  /// markers can be tracked or a marker's body is unknown.
  FrameIk(const model::Model& model, const model::MarkerSet& markers, const std::vector<std::string>& trial_names,
          const MarkerWeights& weights, const IkOptions& options = {});

  /// Solves one frame (3 x trial markers, metres, NaN = missing) from the warm start q
  /// (full coordinates; updated in place). Needs at least 3 present markers... else leaves q.
  IkFrameResult solve(const Eigen::Matrix3Xd& frame, VecX<double>& q) const;

  /// A starting pose for the first frame: the root (first six coordinates) fitted to the
  /// markers of the root body from several headings, the rest at zero, then a full solve.
  IkFrameResult solveFromScratch(const Eigen::Matrix3Xd& frame, VecX<double>& q) const;

  /// Model marker positions (3 x tracked markers) at q.
  Eigen::Matrix3Xd modelMarkers(const VecX<double>& q) const;

  const std::vector<IkMarker>& markers() const { return markers_; }
  const model::Model& model() const { return model_; }

 private:
  IkFrameResult solveSubset(const Eigen::Matrix3Xd& frame, VecX<double>& q, const std::vector<int>& free_coordinates,
                            bool root_markers_only) const;

  const model::Model& model_;
  std::vector<IkMarker> markers_;
  IkOptions options_;
  dynamics::CoordinateReduction reduction_;
};

}  // namespace rea::prep
