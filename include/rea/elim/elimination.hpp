// Residual elimination (paper Eq. 1): the minimum-norm change δq̈ of the desired accelerations
// that satisfies the six root (pelvis) equations A q̈ + b = 0 exactly.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/QR>

#include <type_traits>

#include "rea/dynamics/spatial.hpp"
#include "rea/elim/estimated_loads.hpp"

namespace rea::elim {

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

/// The upper-triangular R with Rᵀ R = A Aᵀ + F Fᵀ, from the QR factorization of [Aᵀ; Fᵀ].
inline Mat6<double> rootFactor(const RootRows<double>& A, const Eigen::Matrix<double, 6, Eigen::Dynamic>& F) {
  Eigen::Matrix<double, Eigen::Dynamic, 6> stacked(A.cols() + F.cols(), 6);
  stacked.topRows(A.cols()) = A.transpose();
  stacked.bottomRows(F.cols()) = F.transpose();
  const Eigen::HouseholderQR<Eigen::Matrix<double, Eigen::Dynamic, 6>> qr(stacked);
  return qr.matrixQR().topRows<6>().triangularView<Eigen::Upper>();
}

/// y = K⁻¹ r with K = Rᵀ R.
inline Vec6<double> solveFactored(const Mat6<double>& R, const Vec6<double>& r) {
  Vec6<double> y = R.transpose().triangularView<Eigen::Lower>().solve(r);
  R.triangularView<Eigen::Upper>().solveInPlace(y);
  return y;
}

/// Eq. 1e (estimated_loads.hpp): Eq. 1 with the unmeasured stances' contact loads sharing the
/// root residual. The edges that carry load come from the schedule, or are chosen first
/// (chooseFreeEdges, on the values);
/// then y = (A Aᵀ + F Fᵀ)⁻¹ (A q̈* + b), q̈ = q̈* − Aᵀ y with F = estimateFactor(St). `qdd` holds
/// q̈* on entry and q̈ on return; `D` = F Fᵀ and `F` receive the estimates' share of K, `Fw`
/// their part of the root rows (A q̈ + b = Fw: the load's generalized forces), `state` the free
/// edges and their forces c. K is factored by QR in double (rootFactor), by Cholesky for other
/// scalars; two refinement passes.
template <class S>
Vec6<S> eliminateWithEstimates(const RootRows<S>& A, const Vec6<S>& b, const Mat6<S>& St, const EstimatedContacts& ec,
                               EstimateState& state, VecX<S>& qdd, Mat6<S>& D, Eigen::Matrix<S, 6, Eigen::Dynamic>& F,
                               Vec6<S>& Fw) {
  Mat6<double> St_value;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) St_value(i, j) = valueOf(St(i, j));
  if (!state.frozen) {
    RootRows<double> A_value(6, A.cols());
    Vec6<double> r_value;
    const Vec6<S> r = A * qdd + b;
    for (int i = 0; i < 6; ++i) {
      r_value[i] = valueOf(r[i]);
      for (int j = 0; j < A.cols(); ++j) A_value(i, j) = valueOf(A(i, j));
    }
    const Eigen::Matrix<double, 6, 6> L =
        Eigen::LLT<Eigen::Matrix<double, 6, 6>>(A_value * A_value.transpose()).matrixL();
    chooseFreeEdges(ec, St_value, L, r_value, state);
  }
  F = estimateFactor<S>(ec, state, St);
  D = F * F.transpose();
  // The refinement iterates on q̈ and the load's scaled coordinates w = Fᵀ y, not on y: y has
  // large components that F maps to nearly nothing, and F (Fᵀ y) recomputed from them would
  // carry their rounding (1e-9 N on the root rows) into every pass.
  Vec6<S> y_total = Vec6<S>::Zero();
  Eigen::Matrix<S, Eigen::Dynamic, 1> w = Eigen::Matrix<S, Eigen::Dynamic, 1>::Zero(F.cols());
  if constexpr (std::is_same_v<S, double>) {
    const Mat6<double> R = rootFactor(A, F);
    for (int pass = 0; pass < 3; ++pass) {
      const Vec6<double> y = solveFactored(R, A * qdd + b - F * w);
      qdd.noalias() -= A.transpose() * y;
      w.noalias() += F.transpose() * y;
      y_total += y;
    }
  } else {
    const Eigen::LLT<Eigen::Matrix<S, 6, 6>> llt(Eigen::Matrix<S, 6, 6>(A * A.transpose() + D));
    for (int pass = 0; pass < 3; ++pass) {
      const Vec6<S> y = llt.solve(Vec6<S>(A * qdd + b - F * w));
      qdd.noalias() -= A.transpose() * y;
      w.noalias() += F.transpose() * y;
      y_total += y;
    }
  }
  Fw = F * w;
  Vec6<double> y_value;
  for (int i = 0; i < 6; ++i) y_value[i] = valueOf(y_total[i]);
  for (EstimateState::Stance& st : state.stances) estimatedWrench(ec, st, St_value, y_value, &st.c);
  return y_total;
}

/// The projector P = I − Aᵀ (A Aᵀ)⁻¹ A onto the null space of the root rows (P² = P, A P = 0):
/// ∂q̈/∂q̈* of Eq. 1, the factor of every analytic sensitivity column, and `Aplus` = A⁺ =
/// Aᵀ (A Aᵀ)⁻¹. With estimated loads (Eq. 1e) the same with K = A Aᵀ + F Fᵀ in place of A Aᵀ
/// (then no longer a projector), K factored by QR (rootFactor): P = I − Zᵀ Z, Aplus = Zᵀ R⁻ᵀ
/// with Z = R⁻ᵀ A.
inline void rootNullProjector(const RootRows<double>& A, const Eigen::Matrix<double, 6, Eigen::Dynamic>& F,
                              Eigen::MatrixXd& P, Eigen::Matrix<double, Eigen::Dynamic, 6>& Aplus) {
  if (F.cols() == 0) {
    const Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt(A * A.transpose());
    P.setIdentity(A.cols(), A.cols());
    for (int j = 0; j < A.cols(); ++j)  // column by column: no 6 x n temporary
      P.col(j).noalias() -= A.transpose() * llt.solve(A.col(j));
    Aplus.noalias() = A.transpose() * llt.solve(Eigen::Matrix<double, 6, 6>::Identity());
    return;
  }
  const Mat6<double> R = rootFactor(A, F);
  const RootRows<double> Z = R.transpose().triangularView<Eigen::Lower>().solve(A);
  P.setIdentity(A.cols(), A.cols());
  P.noalias() -= Z.transpose() * Z;
  const Mat6<double> Rinv_t = R.transpose().triangularView<Eigen::Lower>().solve(Mat6<double>::Identity());
  Aplus.noalias() = Z.transpose() * Rinv_t;
}
inline void rootNullProjector(const RootRows<double>& A, Eigen::MatrixXd& P) {
  Eigen::Matrix<double, Eigen::Dynamic, 6> Aplus(A.cols(), 6);
  rootNullProjector(A, Eigen::Matrix<double, 6, Eigen::Dynamic>(6, 0), P, Aplus);
}

}  // namespace rea::elim
