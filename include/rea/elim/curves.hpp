// The tracked curves of the enhanced REA (paper Eq. 3, Mod 2): per coordinate, the tracked
// acceleration is 4 polynomial + H cosine + H sine terms over the trial window,
//   q̈'_j(t) = a0 + a1 t + a2 t² + a3 t³ + Σ_{k=1..H} a_{2k+2} cos kωt + a_{2k+3} sin kωt,
// ω = 2π / T with T the window length and t measured from the window start. The paper's H is 8
// (20 coefficients); a window of several gait cycles needs more (harmonicsToFollow). q̇' and q'
// are its closed-form integrals plus integration constants q̇'(0), q'(0). The constants are
// fitted together with the coefficients to the inverse-kinematics curve (least squares over the
// frames) and then held fixed: the optimizer moves only the coefficients (Mod 2), so the
// design-variable count per coordinate is the paper's 20 at H = 8. The curves enter the feedback
// law linearly, which is why their sensitivity columns are analytic (curveBasis).
#pragma once

#include <Eigen/Core>

namespace rea::elim {

constexpr int kPaperHarmonics = 8;  ///< paper Eq. 3: 8 harmonics, a0 ... a19
constexpr int kMaxHarmonics = 40;   ///< most a window may be given (curves.harmonics)

/// Coefficients per coordinate for H harmonics: 4 polynomial terms and a cosine and a sine each.
constexpr int curveTerms(int harmonics) { return 4 + 2 * harmonics; }

/// Basis values at time t for angular frequency omega: phi (q̈' per coefficient), Phi1 (its
/// integral from 0, q̇' per coefficient) and Phi2 (its double integral, q' per coefficient).
/// Each pointer holds curveTerms(harmonics) values, in the paper's order (1, t, t², t³, cos ωt,
/// sin ωt, cos 2ωt, sin 2ωt, ..., cos Hωt, sin Hωt).
void curveBasis(double t, double omega, int harmonics, double* phi, double* Phi1, double* Phi2);

/// Reference values of all coordinates at one time: q', q̇', q̈'.
struct CurvePoint {
  CurvePoint() = default;
  /// Sized for n coordinates and `terms` basis terms (TrackedCurves::terms()), so that evaluate()
  /// into it does not allocate; a point of another size is resized by evaluate().
  CurvePoint(int n, int terms) : q(n), v(n), a(n), phi(terms), Phi1(terms), Phi2(terms) {}
  Eigen::VectorXd q, v, a;
  Eigen::VectorXd phi, Phi1, Phi2;  ///< the basis at that time
};

/// n curves of paper Eq. 3.
struct TrackedCurves {
  double omega = 0.0;               ///< 2π / window length
  int harmonics = kPaperHarmonics;  ///< H
  Eigen::VectorXd q0, v0;           ///< integration constants q'(0), q̇'(0) per coordinate (fixed)
  Eigen::MatrixXd a;                ///< n x curveTerms(H) coefficients (Mod 2 design variables)

  int size() const { return int(a.rows()); }
  int terms() const { return curveTerms(harmonics); }
  /// q', q̇', q̈' at time t (no allocation once `out` is sized).
  void evaluate(double t, CurvePoint& out) const;
};

/// Least-squares fit of the curves (constants and coefficients) to sampled coordinates
/// `values` (frames x n) at `times` (seconds from the window start), with ω = 2π / period.
/// The basis columns are nearly collinear over one period (t⁴/12 and the first harmonic's
/// double integral, for example), so the fit is the minimum-norm solution on scaled columns
/// (complete orthogonal decomposition): coefficients stay moderate and the fit is unique.
TrackedCurves fitCurves(const Eigen::VectorXd& times, const Eigen::MatrixXd& values, double period,
                        int harmonics = kPaperHarmonics);

/// How closely the curves follow the sampled coordinates they were fitted to: per coordinate,
/// the RMS of q' − q over the frames. Eq. 3 has H harmonics of the window, so the longer the
/// window against a gait cycle, the less of the motion 8 of them can hold.
Eigen::VectorXd curveFitRms(const TrackedCurves& curves, const Eigen::VectorXd& times, const Eigen::MatrixXd& values);

/// Most harmonics a window of `frames` frames can be fitted with: the curve's 2 constants and
/// its coefficients must not outnumber the frames.
int maxHarmonicsFor(int frames);

/// The fewest harmonics, from the paper's 8 up to maxHarmonicsFor(frames), whose fit follows
/// every coordinate within its `tolerance` (RMS over the frames); the most where none does. One
/// gait cycle keeps the paper's 8; a window of several cycles gets about 8 per cycle.
int harmonicsToFollow(const Eigen::VectorXd& times, const Eigen::MatrixXd& values, double period,
                      const Eigen::VectorXd& tolerance);

}  // namespace rea::elim
