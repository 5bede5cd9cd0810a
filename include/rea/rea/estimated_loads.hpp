// Beyond the paper: stances that no force plate measures (a foot beside the plates, a treadmill
// before the subject steps on, the steps of a staircase without plates). During such a stance
// the foot gets the contact load the six root equations need, and Eq. 1 is generalised to share
// the root residual between that load and δq̈ in minimum norm:
//
//   min ½|δq̈|² + ½|u|² / (α s²)   subject to   A (q̈* + δq̈) + b − C u = 0,        (Eq. 1e)
//
//   u = (vertical forces at the foot's support points, the horizontal force at their centroid,
//        the vertical free moment / L),   C = St X (6 × m),
//
// X the world wrench (at the origin, [moment; force]) of each unit of u and St the six root
// joints' motion subspaces, so C u is what the load adds to the root rows. The solution is
//
//   K = A Aᵀ + α s² C Cᵀ,   y = K⁻¹ (A q̈* + b),   δq̈ = −Aᵀ y,   u = α s² Cᵀ y,
//
// and A q̈ + b = C u: the residual is exactly the estimated load's. s = κ M (M the model's mass,
// κ = `cost_ratio`, 100): per unit of the acceleration it would give the whole body, the load is
// κ times cheaper than δq̈, so it carries all but about 1/κ² of what it can represent, and δq̈
// what it cannot (a foot on two support points cannot hold a moment about the line through
// them). α ∈ [0, 1] ramps the load in and out over `ramp_s` at the ends of the stance. The
// support points are the foot's measured markers at time t dropped onto the stance's floor, so
// the load acts where that foot stands; a support point whose vertical share comes out negative
// is dropped and the solve repeated, so every vertical force is ≥ 0 and the centre of pressure
// lies within the convex hull of the support points that remain.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "rea/dynamics/spatial.hpp"

namespace rea::rea {

template <class S>
using Mat6 = Eigen::Matrix<S, 6, 6>;

/// One stance of one foot that no load measures, in window time.
struct EstimatedStance {
  std::string link;         ///< the foot's body (URDF link), e.g. calcn_l
  int body = -1;            ///< its dynamics body
  double start = 0.0, end = 0.0;  ///< s from the window start
  double floor_height = 0.0;      ///< m, model frame (Y up)
  /// Whether the load ramps in at the start and out at the end: not at an end where the stance
  /// goes on beyond the window (the foot was standing before it began).
  bool ramp_in = true, ramp_out = true;
  std::vector<int> columns;       ///< the foot's markers in `EstimatedContacts::markers`
};

/// Every unmeasured stance of a run and what its support points are made of.
struct EstimatedContacts {
  std::vector<EstimatedStance> stances;
  Eigen::VectorXd times;                  ///< the measured marker frames (s from the window start)
  std::vector<Eigen::Matrix3Xd> markers;  ///< the measured markers at those frames (model frame)
  double cost_ratio = 100.0;              ///< κ
  double total_mass = 0.0;                ///< M (kg); s = κ M
  double ramp_s = 0.02;
  double free_moment_arm = 0.1;           ///< L (m): the free moment's unit is a force over L

  bool empty() const { return stances.empty(); }
  double scale() const { return cost_ratio * total_mass; }
  /// α of stance k at t: 0 outside it, a smooth ramp at its ends, 1 inside.
  double activation(int k, double t) const;
  /// Stance k's support points at t: its markers, interpolated between frames, on its floor.
  void supportPoints(int k, double t, std::vector<Eigen::Vector3d>& out) const;
};

/// The estimated loads at one evaluation: per stance, its activation, support points, which of
/// them carry load, and X (6 × m, the world wrench per unit of u); decided in double and then
/// shared by the Jet evaluations of the same stage.
struct EstimateState {
  struct Stance {
    double alpha = 0.0;
    std::vector<Eigen::Vector3d> points;
    std::vector<char> active;  ///< per support point
    Eigen::Matrix<double, 6, Eigen::Dynamic> X;
    Eigen::VectorXd u;         ///< the load's coordinates (double), after the solve
  };
  std::vector<Stance> stances;
  bool any = false;  ///< some stance has α > 0
};

/// Sets each stance's activation and support points at t (all points active) and X.
void prepareEstimates(const EstimatedContacts& ec, double t, EstimateState& state);

/// X of one stance from its active points (columns: vertical force per active point, the two
/// horizontal forces at their centroid, the free moment over L).
void buildWrenchBasis(const EstimatedContacts& ec, EstimateState::Stance& st);

/// α s² St (X Xᵀ) Stᵀ summed over the active stances: the estimated loads' share of K.
template <class S>
Mat6<S> estimateMatrix(const EstimatedContacts& ec, const EstimateState& state, const Mat6<S>& St) {
  Mat6<S> D = Mat6<S>::Zero();
  const double s2 = ec.scale() * ec.scale();
  for (const EstimateState::Stance& st : state.stances) {
    if (st.alpha <= 0.0 || st.X.cols() == 0) continue;
    const Mat6<double> E = st.X * st.X.transpose();
    D += (st.alpha * s2) * (St * E.cast<S>() * St.transpose());
  }
  return D;
}

/// The estimated load of stance k as a world wrench at the origin, [moment; force], from the
/// multiplier y of Eq. 1e: X u with u = α s² Xᵀ Stᵀ y.
Vec6<double> estimatedWrench(const EstimatedContacts& ec, const EstimateState::Stance& st,
                             const Mat6<double>& St, const Vec6<double>& y, Eigen::VectorXd* u = nullptr);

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

}  // namespace rea::rea
