// The solve of a least-squares problem (problem.hpp: solve): Ceres's Levenberg–Marquardt over
// scaled (or logarithmic) variables, the problem's own Jacobian behind a ceres::CostFunction,
// the progress line, the stop in words.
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
