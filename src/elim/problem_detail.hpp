// What problem.cpp and shared_problem.cpp share. Internal to src/elim.
#pragma once

#include <Eigen/Core>

#include "rea/elim/problem.hpp"

namespace rea::elim::detail {

/// Adds one trial's squared unweighted marker distances (|r_m|² / w_m, rows from `row`) and
/// their count: the marker RMS from weighted residual rows.
void addMarkerSquares(const ReaProblem& problem, const Eigen::VectorXd& r, long row, double& sum, long& count);

}  // namespace rea::elim::detail
