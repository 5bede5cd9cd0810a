// Residual elimination (paper Eq. 1): the minimum-norm change δq̈ of the desired accelerations
// that satisfies the six root (pelvis) equations A q̈ + b = 0 exactly.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "rea/dynamics/spatial.hpp"

namespace rea::rea {

template <class S>
using RootRows = Eigen::Matrix<S, 6, Eigen::Dynamic>;

/// Paper Eq. 1: q̈ = q̈* + δq̈ with δq̈ = −Aᵀ (A Aᵀ)⁻¹ (A q̈* + b), the pseudo-inverse solution
/// of A δq̈ = −(A q̈* + b). `qdd` holds q̈* on entry and q̈ on return. A = [M11 M12] has full row
/// rank because M is positive definite, so A Aᵀ is positive definite and its Cholesky factor
/// exists; since A Aᵀ squares A's conditioning, one refinement pass repeats the correction with
/// the remaining residual (it takes the root residual from ~1e-9 to rounding level). Returns
/// the Lagrange-like multiplier y summed over both passes (δq̈ = −Aᵀ y).
template <class S>
Vec6<S> eliminateResiduals(const RootRows<S>& A, const Vec6<S>& b, VecX<S>& qdd) {
  const Eigen::Matrix<S, 6, 6> AAt = A * A.transpose();
  const Eigen::LLT<Eigen::Matrix<S, 6, 6>> llt(AAt);
  Vec6<S> y_total = Vec6<S>::Zero();
  for (int pass = 0; pass < 2; ++pass) {
    const Vec6<S> r = A * qdd + b;
    const Vec6<S> y = llt.solve(r);
    qdd.noalias() -= A.transpose() * y;
    y_total += y;
  }
  return y_total;
}

/// The projector P = I − Aᵀ (A Aᵀ)⁻¹ A onto the null space of the root rows (P² = P, A P = 0):
/// ∂q̈/∂q̈* of Eq. 1, the factor of every analytic sensitivity column.
inline void rootNullProjector(const RootRows<double>& A, Eigen::MatrixXd& P) {
  const Eigen::Matrix<double, 6, 6> AAt = A * A.transpose();
  const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(AAt);
  P.setIdentity(A.cols(), A.cols());
  for (int j = 0; j < A.cols(); ++j)  // column by column: no 6 x n temporary
    P.col(j).noalias() -= A.transpose() * llt.solve(A.col(j));
}

}  // namespace rea::rea
