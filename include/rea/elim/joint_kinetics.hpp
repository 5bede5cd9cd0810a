// Net joint moments (and forces, for translational coordinates) and joint powers of a motion:
// inverse dynamics of q, q̇, q̈ with the model's parameters and the loads that act,
//
//   τ = M(q) q̈ + h(q, q̇) − Jᵀ F_ext,      P_j = τ_j q̇_j,
//
// at every frame, over the full coordinates. The six root rows of τ are the pelvis residual load
// in generalized coordinates: zero for the REA's own motion (to rounding), what a lab's inverse
// dynamics leaves for the IK motion. Written as OpenSim-style .sto files with OpenSim's column
// names (`<coordinate>_moment`, `<coordinate>_force`, and `<coordinate>_power`).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "rea/dynamics/algorithms.hpp"
#include "rea/io/storage.hpp"
#include "rea/model/model.hpp"

namespace rea::elim {

struct JointKinetics {
  Eigen::MatrixXd tau;    ///< frames × nv: N·m (revolute) or N (prismatic)
  Eigen::MatrixXd power;  ///< frames × nv: W
};

/// τ and P at every frame from full-coordinate q, q̇, q̈ (frames × nv) and the loads at each frame.
JointKinetics jointKinetics(const model::Model& model, const model::Parameters<double>& params,
                            const Eigen::MatrixXd& q, const Eigen::MatrixXd& qd, const Eigen::MatrixXd& qdd,
                            const std::vector<dynamics::Wrenches<double>>& loads, const Eigen::Vector3d& gravity);

/// τ as OpenSim names it (`<coordinate>_moment` or `_force`); divided by `per_kg` when > 0
/// (N·m/kg, N/kg). `times` in s.
io::Storage jointMomentsStorage(const model::Model& model, const Eigen::VectorXd& times, const Eigen::MatrixXd& tau,
                                const std::string& what, double per_kg = 0.0);

/// P as `<coordinate>_power` (W).
io::Storage jointPowersStorage(const model::Model& model, const Eigen::VectorXd& times, const Eigen::MatrixXd& power,
                               const std::string& what);

}  // namespace rea::elim
