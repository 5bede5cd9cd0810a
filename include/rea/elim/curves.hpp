// The tracked curves of the enhanced REA (paper Eq. 3, Mod 2): per coordinate, the tracked
// acceleration is 4 polynomial + 8 cosine + 8 sine terms over the trial window,
//   q̈'_j(t) = a0 + a1 t + a2 t² + a3 t³ + Σ_{k=1..8} a_{2k+2} cos kωt + a_{2k+3} sin kωt,
// ω = 2π / T with T the window length and t measured from the window start. q̇' and q' are its
// closed-form integrals plus integration constants q̇'(0), q'(0). The constants are fitted
// together with the 20 coefficients to the inverse-kinematics curve (least squares over the
// frames) and then held fixed: the optimizer moves only the 20 coefficients (Mod 2), so the
// design-variable count per coordinate is the paper's 20. The curves enter the feedback law
// linearly, which is why their sensitivity columns are analytic (curveBasis).
#pragma once

#include <Eigen/Core>

namespace rea::elim {

constexpr int kCurveTerms = 20;  ///< paper Eq. 3: a0 ... a19

/// Basis values at time t for angular frequency omega: phi (q̈' per coefficient), Phi1 (its
/// integral from 0, q̇' per coefficient) and Phi2 (its double integral, q' per coefficient).
/// Each pointer holds kCurveTerms values, in the paper's order (1, t, t², t³, cos ωt, sin ωt,
/// cos 2ωt, sin 2ωt, ..., cos 8ωt, sin 8ωt).
void curveBasis(double t, double omega, double* phi, double* Phi1, double* Phi2);

/// Reference values of all coordinates at one time: q', q̇', q̈'.
struct CurvePoint {
  CurvePoint() = default;
  /// Sized for n coordinates, so that evaluate() into it does not allocate.
  explicit CurvePoint(int n) : q(n), v(n), a(n) {}
  Eigen::VectorXd q, v, a;
  Eigen::Matrix<double, kCurveTerms, 1> phi, Phi1, Phi2;  ///< the basis at that time
};

/// n curves of paper Eq. 3.
struct TrackedCurves {
  double omega = 0.0;      ///< 2π / window length
  Eigen::VectorXd q0, v0;  ///< integration constants q'(0), q̇'(0) per coordinate (fixed)
  Eigen::MatrixXd a;       ///< n x 20 coefficients (Mod 2 design variables)

  int size() const { return int(a.rows()); }
  /// q', q̇', q̈' at time t (no allocation once `out` is sized).
  void evaluate(double t, CurvePoint& out) const;
};

/// Least-squares fit of the curves (constants and coefficients) to sampled coordinates
/// `values` (frames x n) at `times` (seconds from the window start), with ω = 2π / period.
/// The 22 basis columns are nearly collinear over one period (t⁴/12 and the first harmonic's
/// double integral, for example), so the fit is the minimum-norm solution on scaled columns
/// (complete orthogonal decomposition): coefficients stay moderate and the fit is unique.
TrackedCurves fitCurves(const Eigen::VectorXd& times, const Eigen::MatrixXd& values, double period);

/// How closely the curves follow the sampled coordinates they were fitted to: per coordinate,
/// the RMS of q' − q over the frames. Eq. 3 has 8 harmonics of the window, so the longer the
/// window against a gait cycle, the less of the motion it can hold.
Eigen::VectorXd curveFitRms(const TrackedCurves& curves, const Eigen::VectorXd& times, const Eigen::MatrixXd& values);

}  // namespace rea::elim
