#include "rea/ik/ik.hpp"

#include <ceres/ceres.h>

#include <Eigen/SVD>
#include <cmath>
#include <limits>

#include "rea/dynamics/algorithms.hpp"

namespace rea::prep {

double MarkerWeights::of(const model::MarkerDef& m) const {
  if (auto it = markers.find(m.name); it != markers.end()) return it->second;
  if (auto it = groups.find(m.group); it != groups.end()) return it->second;
  return default_weight;
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool present(const Eigen::Matrix3Xd& frame, int column) { return frame.col(column).allFinite(); }

/// Weighted marker residuals of one frame as a function of a subset of the reduced coordinates
/// (the rest held at their values in `base`), with the analytic Jacobian J_point · G.
class MarkerResiduals : public ceres::CostFunction {
 public:
  MarkerResiduals(const model::Model& model, const dynamics::CoordinateReduction& reduction,
                  std::vector<const IkMarker*> markers, const Eigen::Matrix3Xd& frame, VecX<double> base_reduced,
                  std::vector<int> free)
      : model_(model),
        reduction_(reduction),
        markers_(std::move(markers)),
        frame_(frame),
        base_(std::move(base_reduced)),
        free_(std::move(free)),
        data_(model),
        column_of_(reduction.nReduced(), -1) {
    set_num_residuals(3 * int(markers_.size()));
    mutable_parameter_block_sizes()->push_back(int(free_.size()));
    for (size_t j = 0; j < free_.size(); ++j) column_of_[free_[j]] = int(j);
  }

  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    q_reduced_ = base_;  // members: no allocation per evaluation
    for (size_t j = 0; j < free_.size(); ++j) q_reduced_[free_[j]] = x[0][j];
    reduction_.expandPositions(q_reduced_, q_);
    dynamics::forwardKinematics(model_, model_.parameters, data_, q_);
    const int k = int(free_.size());
    for (size_t m = 0; m < markers_.size(); ++m) {
      const IkMarker& mk = *markers_[m];
      const double s = std::sqrt(mk.weight);
      const Vec3<double> p = dynamics::pointPosition(data_, mk.body, mk.offset);
      Eigen::Map<Vec3<double>>(residuals + 3 * m) = s * (p - frame_.col(mk.trial_index));
      if (!jacobians || !jacobians[0]) continue;
      dynamics::pointJacobian(model_, data_, mk.body, p, J_);
      Eigen::Map<Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>> out(jacobians[0] + 3 * m * k, 3, k);
      out.setZero();
      for (int i = 0; i < model_.nv(); ++i) {
        const int col = column_of_[reduction_.reducedIndexOf(i)];
        if (col >= 0) out.col(col) += s * reduction_.factorOf(i) * J_.col(i);
      }
    }
    return true;
  }

 private:
  const model::Model& model_;
  const dynamics::CoordinateReduction& reduction_;
  std::vector<const IkMarker*> markers_;
  const Eigen::Matrix3Xd& frame_;
  VecX<double> base_;
  std::vector<int> free_;
  mutable dynamics::Data<double> data_;
  mutable VecX<double> q_reduced_, q_;
  mutable Eigen::Matrix<double, 3, Eigen::Dynamic> J_;
  std::vector<int> column_of_;
};

VecX<double> reducedOf(const dynamics::CoordinateReduction& red, const VecX<double>& q) {
  VecX<double> r(red.nReduced());
  for (int k = 0; k < red.nReduced(); ++k) r[k] = q[red.independent()[k]];
  return r;
}

}  // namespace

FrameIk::FrameIk(const model::Model& model, const model::MarkerSet& set, const std::vector<std::string>& trial_names,
                 const MarkerWeights& weights, const IkOptions& options)
    : model_(model), options_(options), reduction_(model) {
  for (const model::MarkerDef& def : set.markers) {
    if (def.static_only) continue;
    IkMarker m;
    m.name = def.name;
    m.group = def.group;
    m.weight = weights.of(def);
    if (m.weight < 0.0 || !std::isfinite(m.weight))
      throw model::ModelError(set.source + ": marker '" + def.name + "': weight must be >= 0");
    for (size_t k = 0; k < trial_names.size(); ++k)
      if (trial_names[k] == def.name) m.trial_index = int(k);
    if (m.trial_index < 0 || m.weight == 0.0) continue;
    const model::LinkFrame& link = model.link(def.body);
    m.body = link.body;
    m.offset = link.pose_in_body.R * def.offset + link.pose_in_body.p;
    markers_.push_back(m);
  }
  if (markers_.size() < 3)
    throw model::ModelError(set.source + ": only " + std::to_string(markers_.size()) +
                            " markers of the set are in the trial with nonzero weight; IK needs 3");
}

IkFrameResult FrameIk::solveSubset(const Eigen::Matrix3Xd& frame, VecX<double>& q, const std::vector<int>& free,
                                   bool root_markers_only) const {
  std::vector<const IkMarker*> used;
  for (const IkMarker& m : markers_)
    if (present(frame, m.trial_index) && (!root_markers_only || m.body == 5)) used.push_back(&m);
  IkFrameResult result;
  result.errors.assign(markers_.size(), kNaN);
  if (used.size() < 3) return result;

  const VecX<double> base = reducedOf(reduction_, q);
  std::vector<double> x(free.size());
  for (size_t j = 0; j < free.size(); ++j) x[j] = base[free[j]];
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  problem.AddResidualBlock(new MarkerResiduals(model_, reduction_, used, frame, base, free), nullptr, x.data());
  if (options_.joint_limits)
    for (size_t j = 0; j < free.size(); ++j) {
      const model::Joint& joint = model_.joints[reduction_.independent()[free[j]]];
      if (joint.lower > -1e100 && joint.upper < 1e100 && joint.lower < joint.upper) {
        x[j] = std::min(std::max(x[j], joint.lower), joint.upper);
        problem.SetParameterLowerBound(x.data(), int(j), joint.lower);
        problem.SetParameterUpperBound(x.data(), int(j), joint.upper);
      }
    }
  ceres::Solver::Options so;
  // 29 unknowns, ~120 residuals: the normal equations (LM-damped) are well conditioned and
  // cheaper than QR of the Jacobian (bench/bench_ik.cpp).
  so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  so.max_num_iterations = options_.max_iterations;
  so.function_tolerance = options_.function_tolerance;
  so.gradient_tolerance = options_.gradient_tolerance;
  so.parameter_tolerance = options_.parameter_tolerance;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);

  VecX<double> reduced = base;
  for (size_t j = 0; j < free.size(); ++j) reduced[free[j]] = x[j];
  reduction_.expandPositions(reduced, q);
  result.weighted_cost = summary.final_cost;
  result.iterations = int(summary.iterations.size());
  result.converged = summary.termination_type == ceres::CONVERGENCE;
  const Eigen::Matrix3Xd model_markers = modelMarkers(q);
  for (size_t m = 0; m < markers_.size(); ++m)
    if (present(frame, markers_[m].trial_index))
      result.errors[m] = (model_markers.col(m) - frame.col(markers_[m].trial_index)).norm();
  return result;
}

IkFrameResult FrameIk::solve(const Eigen::Matrix3Xd& frame, VecX<double>& q) const {
  std::vector<int> all(reduction_.nReduced());
  for (int k = 0; k < reduction_.nReduced(); ++k) all[k] = k;
  return solveSubset(frame, q, all, false);
}

IkFrameResult FrameIk::solveFromScratch(const Eigen::Matrix3Xd& frame, VecX<double>& q) const {
  q.setZero(model_.nv());
  bool root_free = model_.hasSixDofRoot();
  for (int j = 0; j < 6 && root_free; ++j) root_free = reduction_.independent()[j] == j;
  if (root_free) {
    // Root first, from four headings about each vertical root axis, keeping the best fit.
    std::vector<int> root = {0, 1, 2, 3, 4, 5};
    VecX<double> best_q = q;
    double best = std::numeric_limits<double>::infinity();
    Vec3<double> centroid = Vec3<double>::Zero();
    int n = 0;
    for (const IkMarker& m : markers_)
      if (m.body == 5 && present(frame, m.trial_index)) {
        centroid += frame.col(m.trial_index);
        ++n;
      }
    for (int turn = 0; turn < 4 && n >= 3; ++turn) {
      VecX<double> trial = VecX<double>::Zero(model_.nv());
      for (int j = 3; j < 6; ++j)
        if (model_.joints[j].axis_kind == model::AxisKind::Y) trial[j] = turn * M_PI / 2;
      for (int j = 0; j < 3; ++j) trial[j] = model_.joints[j].axis.dot(centroid / n);
      const IkFrameResult r = solveSubset(frame, trial, root, true);
      if (r.weighted_cost < best) {
        best = r.weighted_cost;
        best_q = trial;
      }
    }
    q = best_q;
  }
  return solve(frame, q);
}

Eigen::Matrix3Xd FrameIk::modelMarkers(const VecX<double>& q) const {
  dynamics::Data<double> data(model_);
  dynamics::forwardKinematics(model_, model_.parameters, data, q);
  Eigen::Matrix3Xd out(3, markers_.size());
  for (size_t m = 0; m < markers_.size(); ++m)
    out.col(m) = dynamics::pointPosition(data, markers_[m].body, markers_[m].offset);
  return out;
}

}  // namespace rea::prep
