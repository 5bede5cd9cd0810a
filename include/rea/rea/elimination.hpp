// Residual elimination (paper Eq. 1): the minimum-norm change δq̈ of the desired accelerations
// that satisfies the six root (pelvis) equations A q̈ + b = 0 exactly.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "rea/dynamics/spatial.hpp"
#include "rea/rea/estimated_loads.hpp"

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

inline double valueOf(double x) { return x; }
template <class J>
double valueOf(const J& x) {
  return x.a;
}

/// Eq. 1e (estimated_loads.hpp): Eq. 1 with the unmeasured stances' contact loads sharing the
/// root residual: y = (A Aᵀ + D)⁻¹ (A q̈* + b), q̈ = q̈* − Aᵀ y, D = estimateMatrix(St). `qdd`
/// holds q̈* on entry and q̈ on return; `D` receives the estimates' share of K and `state` the
/// support points that carry load (a point whose vertical share would be negative is dropped,
/// one at a time, and the solve repeated from q̈*) and each load's coordinates u. Two refinement
/// passes; then A q̈ + b = D y to rounding.
template <class S>
Vec6<S> eliminateWithEstimates(const RootRows<S>& A, const Vec6<S>& b, const Mat6<S>& St,
                               const EstimatedContacts& ec, EstimateState& state, VecX<S>& qdd,
                               Mat6<S>& D) {
  const VecX<S> desired = qdd;
  const Eigen::Matrix<S, 6, 6> AAt = A * A.transpose();
  Mat6<double> St_value;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) St_value(i, j) = valueOf(St(i, j));
  for (;;) {
    D = estimateMatrix<S>(ec, state, St);
    const Eigen::LLT<Eigen::Matrix<S, 6, 6>> llt(Eigen::Matrix<S, 6, 6>(AAt + D));
    Vec6<S> y_total = Vec6<S>::Zero();
    qdd = desired;
    for (int pass = 0; pass < 3; ++pass) {  // K is less well conditioned than A Aᵀ: one more pass
      const Vec6<S> r = A * qdd + b - D * y_total;
      const Vec6<S> y = llt.solve(r);
      qdd.noalias() -= A.transpose() * y;
      y_total += y;
    }
    Vec6<double> y_value;
    for (int i = 0; i < 6; ++i) y_value[i] = valueOf(y_total[i]);
    bool dropped = false;
    for (EstimateState::Stance& st : state.stances) {
      estimatedWrench(ec, st, St_value, y_value, &st.u);
      int worst = -1, col = 0;
      double most_negative = -1e-9 * ec.scale();
      for (size_t k = 0; k < st.points.size(); ++k) {
        if (!st.active[k]) continue;
        if (st.u[col] < most_negative) most_negative = st.u[col], worst = int(k);
        ++col;
      }
      if (worst < 0) continue;
      st.active[size_t(worst)] = 0;
      buildWrenchBasis(ec, st);
      dropped = true;
      break;  // one point at a time: dropping one changes every other share
    }
    if (!dropped) return y_total;
  }
}

/// The projector P = I − Aᵀ (A Aᵀ)⁻¹ A onto the null space of the root rows (P² = P, A P = 0):
/// ∂q̈/∂q̈* of Eq. 1, the factor of every analytic sensitivity column. With estimated loads
/// (Eq. 1e) the same with K = A Aᵀ + D in place of A Aᵀ (then no longer a projector), and
/// `Aplus` = Aᵀ K⁻¹ (A⁺ without them).
inline void rootNullProjector(const RootRows<double>& A, const Mat6<double>& D, Eigen::MatrixXd& P,
                              Eigen::Matrix<double, Eigen::Dynamic, 6>& Aplus) {
  const Eigen::Matrix<double, 6, 6> K = A * A.transpose() + D;
  const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(K);
  P.setIdentity(A.cols(), A.cols());
  for (int j = 0; j < A.cols(); ++j)  // column by column: no 6 x n temporary
    P.col(j).noalias() -= A.transpose() * llt.solve(A.col(j));
  Aplus.noalias() = A.transpose() * llt.solve(Eigen::Matrix<double, 6, 6>::Identity());
}
inline void rootNullProjector(const RootRows<double>& A, Eigen::MatrixXd& P) {
  Eigen::Matrix<double, Eigen::Dynamic, 6> Aplus(A.cols(), 6);
  rootNullProjector(A, Mat6<double>::Zero(), P, Aplus);
}

}  // namespace rea::rea
