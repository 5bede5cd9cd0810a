// Internal to rollout.cpp: the exact columns ∂q̈/∂θ of the inertial design variables (Mod 4:
// mass, principal moments of inertia and centre of mass of each body), from the dynamics'
// linearity in each body's inertia instead of Jets through the whole model. With q̈ = q̈* − Aᵀy
// and A q̈ + b = 0 (Eq. 1), differentiating at fixed state gives
//   dq̈ = −P Gᵀ ∂(M ŷ)/∂θ − A⁺ ∂τ_root(q, q̇, q̈)/∂θ,   ŷ = [y; 0],
// and a body's inertia enters both only through its own spatial force: f_b = I_b a_b +
// v_b ×* I_b v_b (recursive Newton–Euler with the actual q̈) and I_b a_root (M ŷ has only root
// accelerations, no velocity, no gravity). Each body's seven parameters are one Jet pass over
// that body alone.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "rea/elim/closed_loop.hpp"
#include "rea/elim/layout.hpp"

namespace rea::elim::detail {

class InertialColumns {
 public:
  InertialColumns(const ClosedLoopModel& cl, const DesignLayout& layout, const Eigen::VectorXd& p);
  /// Design-parameter indices (0-based within the parameter variables) this class fills.
  const std::vector<int>& handled() const { return handled_; }
  /// Fills columns handled()[k] of Fpi at the stage (q, v) with accelerations qdd and
  /// multiplier y (closedLoopAcceleration's work.y), projector P and A⁺.
  void fill(const model::Parameters<double>& params, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
            const Eigen::VectorXd& qdd, const Vec6<double>& y, const Eigen::MatrixXd& P,
            const Eigen::Matrix<double, Eigen::Dynamic, 6>& Aplus, Eigen::MatrixXd& Fpi);

 private:
  struct Var {
    int param = -1;  ///< index within the parameter variables
    int body = -1;
    int component = -1;  ///< 0 mass, 1-3 COM x y z, 4-6 Ixx Iyy Izz
  };
  const ClosedLoopModel& cl_;
  std::vector<Var> vars_;
  std::vector<int> handled_, bodies_;
  std::vector<int> mass_vars_;  ///< vars_ indices of masses (for the total-mass hold)
  double held_total_ = 0.0, design_mass_sum_ = 0.0;
  std::vector<double> design_mass_;
  dynamics::Data<double> data_;
  Eigen::VectorXd q_full_, v_full_, a_full_;
  Eigen::MatrixXd dtau_, dMy_full_, dMy_, cols_;  ///< 6 x 7, nf x 7, n x 7, n x 7 per body
};

}  // namespace rea::elim::detail
