// Beyond the paper: stances that no force plate measures (a foot beside the plates, a treadmill
// before the subject steps on, the steps of a staircase without plates). During such a stance
// the foot gets the contact load the six root equations need, and Eq. 1 is generalised to share
// the root residual between that load and δq̈ in minimum norm:
//
//   min ½|δq̈|² + ½|c|² / (α s²)   subject to   A (q̈* + δq̈) + b − C c = 0,  c ≥ 0   (Eq. 1e)
//
// The load is a contact load with m = n + 6 columns for n support points: a vertical force
// c_i ≥ 0 at each support point, and at their centroid a horizontal force along x and along z
// and a free moment about the vertical, each as a pair of columns of opposite sign (c ≥ 0 on
// both; at most one carries load). So every vertical force is ≥ 0 and the centre of pressure
// stays within the convex hull of the support points; the horizontal force and the free moment
// are as free as the root rows need (a friction pyramid per point was tried first: its edges
// switching on and off put kinks into the cost at every switching state).
// C = St X (6 × m): X the world wrench (at the origin, [moment; force]) of each edge force and St
// the six root joints' motion subspaces, so C c is what the load adds to the root rows.
//
// With the edges that carry load (c > 0) fixed, the solution is Eq. 1's with K = A Aᵀ + α s² C Cᵀ:
//
//   y = K⁻¹ (A q̈* + b),   δq̈ = −Aᵀ y,   c = α s² Cᵀ y,   A q̈ + b = C c,
//
// so the residual is exactly the estimated load's. Which edges carry load is a non-negative
// least-squares problem in c alone (δq̈ eliminated: min |L⁻¹(A q̈* + b − C c)|² + |c|²/(α s²),
// A Aᵀ = L Lᵀ), solved by Lawson and Hanson's active-set algorithm; its solution is unique and
// continuous in the state. s = κ M (M the model's mass, κ = `cost_ratio`, 100): per unit of the
// acceleration it would give the whole body, the load is κ times cheaper than δq̈, so it carries
// all but about 1/κ² of what it can, and δq̈ the rest (a pull, or a moment two support points
// cannot hold). α ∈ [0, 1] ramps the load in and out over `ramp_s` at the ends of the stance.
// The support points are the foot's measured markers at time t dropped onto the stance's floor.
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rea/dynamics/spatial.hpp"

namespace rea::elim {

template <class S>
using Mat6 = Eigen::Matrix<S, 6, 6>;

/// One stance of one foot that no load measures, in window time.
struct EstimatedStance {
  std::string link;               ///< the foot's body (URDF link), e.g. calcn_l
  int body = -1;                  ///< its dynamics body
  double start = 0.0, end = 0.0;  ///< s from the window start
  double floor_height = 0.0;      ///< m, model frame (Y up)
  /// Whether the load ramps in at the start and out at the end: not at an end where the stance
  /// goes on beyond the window (the foot was standing before it began).
  bool ramp_in = true, ramp_out = true;
  std::vector<int> columns;  ///< the foot's markers in `EstimatedContacts::markers`
};

/// Which edges carry load, frozen over the window between two Jacobians of the solve: the loop is
/// then smooth in the state and the design variables within an iteration (an edge switching on or
/// off inside a rollout puts a kink into the cost at every switching state, and Levenberg–
/// Marquardt crawled over them: 200 iterations on a walking cycle instead of 65). Each Jacobian
/// takes the edges its own point's rollout chooses (ReaProblem::normalEquations), so the cost
/// there is the true one and a trial step is judged with the edges of the point it starts from.
struct EdgeSchedule {
  std::vector<double> times;                         ///< sample times, ascending
  std::vector<std::vector<std::vector<char>>> free;  ///< per sample, per stance, per edge
  bool empty() const { return times.empty(); }
  /// The sample nearest t (-1 when empty).
  int nearest(double t) const;
  /// Samples whose free edges differ from `other`'s at the same time (all when the times differ).
  int differences(const EdgeSchedule& other) const;
};

/// Every unmeasured stance of a run and what its support points are made of.
struct EstimatedContacts {
  std::vector<EstimatedStance> stances;
  Eigen::VectorXd times;                  ///< the measured marker frames (s from the window start)
  std::vector<Eigen::Matrix3Xd> markers;  ///< the measured markers at those frames (model frame)
  double cost_ratio = 100.0;              ///< κ
  double total_mass = 0.0;                ///< M (kg); s = κ M
  double ramp_s = 0.02;
  double free_moment_arm = 0.1;  ///< L (m): the free moment's unit is a force over L
  /// Empty: each evaluation chooses its edges (NNLS). A cache of the solve (mutable: the problem
  /// refreshes it at each Jacobian, before the stages are evaluated in parallel).
  mutable EdgeSchedule schedule;

  bool empty() const { return stances.empty(); }
  double scale() const { return cost_ratio * total_mass; }
  /// α of stance k at t: 0 outside it, a smooth ramp at its ends, 1 inside.
  double activation(int k, double t) const;
  /// Stance k's support points at t: its markers, interpolated between frames, on its floor.
  void supportPoints(int k, double t, std::vector<Eigen::Vector3d>& out) const;
};

/// The estimated loads at one evaluation: per stance, its activation, support points, the world
/// wrench of every edge force (Xall) and which edges carry load; decided in double and then
/// shared by the Jet evaluations of the same stage.
struct EstimateState {
  struct Stance {
    double alpha = 0.0;
    std::vector<Eigen::Vector3d> points;
    Eigen::Matrix<double, 6, Eigen::Dynamic> Xall;  ///< 6 × (points + 6): the contact load's columns
    std::vector<char> free;                         ///< per edge: carries load
    Eigen::Matrix<double, 6, Eigen::Dynamic> X;     ///< Xall's free columns
    Eigen::VectorXd c;                              ///< the free edges' forces (double)
  };
  std::vector<Stance> stances;
  bool any = false;     ///< some stance has α > 0
  bool frozen = false;  ///< the free edges came from the schedule, not from NNLS
};

/// Sets each stance's activation, support points and edge wrenches at t, and its free edges from
/// the schedule when there is one (else none yet: chooseFreeEdges).
void prepareEstimates(const EstimatedContacts& ec, double t, EstimateState& state);

/// X of one stance from its free edges.
void selectFreeEdges(EstimateState::Stance& st);

/// Which edges carry load (Eq. 1e's sign constraints, Lawson–Hanson NNLS on the root residual
/// r = A q̈* + b with δq̈ eliminated; `L` the Cholesky factor of A Aᵀ); sets each stance's free
/// edges and X.
void chooseFreeEdges(const EstimatedContacts& ec, const Mat6<double>& St, const Eigen::Matrix<double, 6, 6>& L,
                     const Vec6<double>& r, EstimateState& state);

/// Lawson and Hanson's non-negative least squares: min |E x − f| subject to x ≥ 0. Returns x;
/// `passive` marks the entries left free (x > 0).
Eigen::VectorXd nonNegativeLeastSquares(const Eigen::MatrixXd& E, const Eigen::VectorXd& f, std::vector<char>& passive);

/// F with F Fᵀ = α s² St X Xᵀ Stᵀ summed over the active stances (6 × Σm, columns √α s St X):
/// K = A Aᵀ + F Fᵀ is factored from [Aᵀ; Fᵀ] by QR, which keeps the factor's conditioning that
/// of the square root of K's (with s = κ M, K's condition number reaches 1e9).
template <class S>
Eigen::Matrix<S, 6, Eigen::Dynamic> estimateFactor(const EstimatedContacts& ec, const EstimateState& state,
                                                   const Mat6<S>& St) {
  int m = 0;
  for (const EstimateState::Stance& st : state.stances)
    if (st.alpha > 0.0) m += int(st.X.cols());
  Eigen::Matrix<S, 6, Eigen::Dynamic> F(6, m);
  int col = 0;
  for (const EstimateState::Stance& st : state.stances) {
    if (st.alpha <= 0.0 || st.X.cols() == 0) continue;
    F.middleCols(col, st.X.cols()) = (std::sqrt(st.alpha) * ec.scale()) * (St * st.X.cast<S>());
    col += int(st.X.cols());
  }
  return F;
}

/// α s² St X Xᵀ Stᵀ over the active stances: the estimated loads' share of K (F Fᵀ).
template <class S>
Mat6<S> estimateMatrix(const EstimatedContacts& ec, const EstimateState& state, const Mat6<S>& St) {
  const Eigen::Matrix<S, 6, Eigen::Dynamic> F = estimateFactor<S>(ec, state, St);
  return F * F.transpose();
}

/// The estimated load of stance k as a world wrench at the origin, [moment; force], from the
/// multiplier y of Eq. 1e: X c with c = α s² Xᵀ Stᵀ y (into `c` when given).
Vec6<double> estimatedWrench(const EstimatedContacts& ec, const EstimateState::Stance& st, const Mat6<double>& St,
                             const Vec6<double>& y, Eigen::VectorXd* c = nullptr);

/// The load track an unmeasured stance's estimated load is reported as ("estimated_calcn_l").
inline std::string estimatedTrackName(const std::string& link) { return "estimated_" + link; }

/// The wrench as force, centre of pressure on the stance's floor (the point of the floor about
/// which the moment is vertical) and vertical free moment.
struct ContactLoad {
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), cop = Eigen::Vector3d::Zero();
  double free_moment = 0.0;
};
/// Without a vertical force the centre of pressure is undefined and `fallback` is reported.
ContactLoad contactLoadOf(const Vec6<double>& wrench, double floor_height,
                          const Eigen::Vector3d& fallback = Eigen::Vector3d::Zero());

}  // namespace rea::elim
