// The REA's closed loop (paper Fig. 2): at time t, from the state (q, q̇), the tracked curves
// (Eq. 3) and the gains (Eq. 4), the desired accelerations (Eq. 2) are corrected by residual
// elimination (Eq. 1) with the trial's measured ground reactions applied to the feet, giving
// the accelerations q̈ that the integrator integrates. Templated on the Scalar of the state and
// the model parameters (double, ceres::Jet<double, 8>), so the same code gives the right-hand
// side and its derivatives with respect to state and model parameters.
//
// Coordinates here are the reduced ones (dynamics::CoordinateReduction): for 2BJM-D the
// thoracic joints follow the lumbar ones, q = G q_r with G constant, so the root rows become
// A G q̈_r + b = 0 and everything else is unchanged.
#pragma once

#include <string>
#include <vector>

#include <ceres/jet.h>

#include "rea/dynamics/algorithms.hpp"
#include "rea/dynamics/coupling.hpp"
#include "rea/dynamics/data.hpp"
#include "rea/io/external_loads.hpp"
#include "rea/model/model.hpp"
#include "rea/elim/curves.hpp"
#include "rea/elim/elimination.hpp"
#include "rea/elim/estimated_loads.hpp"
#include "rea/elim/feedback.hpp"

namespace rea::elim {

using Jet8 = ceres::Jet<double, 8>;

/// Measured ground reactions as applied loads: each load acts on one dynamics body, sampled at
/// `times` (s from the window start) and linearly interpolated between samples.
struct GroundLoads {
  struct Track {
    std::string name, link;
    int body = -1;
    Eigen::Matrix3Xd force, point, torque;
    Eigen::Matrix3Xd moment_origin;  ///< point × force + torque: the moment about the origin
  };
  Eigen::VectorXd times;
  std::vector<Track> tracks;

  /// Loads of `reactions` (times shifted by −t0) on the bodies of `model`; throws
  /// model::ModelError naming a body the model lacks.
  static GroundLoads from(const io::GroundReactions& reactions, const model::Model& model, double t0);
  /// The loads at t (clamped to the sampled range) into preallocated `out`: force and moment
  /// about the origin linearly interpolated, applied at the origin (the same wrench).
  template <class S>
  void at(double t, dynamics::Wrenches<S>& out) const;
  /// Appends a track (force, point, torque filled), deriving its moment about the origin.
  void add(Track track);
  /// Track k's centre of pressure at t, interpolated (for reports).
  Eigen::Vector3d pointAt(double t, int k) const;
  /// Track k's force at t, interpolated.
  Eigen::Vector3d forceAt(double t, int k) const;
  /// Total force of all tracks at t, interpolated.
  Eigen::Vector3d totalForceAt(double t) const;

 private:
  double weight(double t, int* i) const;
};

/// One load track's registration to the marker frame (`rea.load_registration`): its centre of
/// pressure shifted by a constant horizontal offset, and a yaw moment proportional to its
/// vertical load added to its free moment — the two ways a plate–camera calibration error or a
/// plate's torque offset shows up (an extension beyond the paper, like the torso-COM adjustment
/// of OpenSim's RRA, but on the loads instead of the body).
struct TrackRegistration {
  Eigen::Vector3d cop_offset = Eigen::Vector3d::Zero();  ///< m, model frame, y = 0
  double yaw_moment_at_weight = 0.0;                     ///< N·m about +Y when this track carries the body weight
  std::string load;                                      ///< the track's name and body, for reports
  /// N, model frame, y = 0: the horizontal force added in proportion to the track's vertical
  /// load, this much at body weight — a plate whose force axes lean against the cameras'
  /// vertical (atan(|f| / W) of tilt), or a belt's drag: the mean horizontal residual force that
  /// no motion absorbs (it moves the whole-body centre of mass as ½ F/m T²).
  Eigen::Vector3d force_at_weight = Eigen::Vector3d::Zero();
  double tiltDeg(double weight_N) const;
};

/// The registration of every load track (the same for all in mode mean_residuals, one per
/// track in mode least_squares).
struct LoadRegistration {
  std::vector<TrackRegistration> tracks;  ///< one per GroundLoads track, in its order
  double weight_N = 0.0;                  ///< the body weight the yaw moments are scaled by
  /// The same offset and yaw moment for each track of `loads`.
  static LoadRegistration uniform(const GroundLoads& loads, const Eigen::Vector3d& cop_offset, double yaw_at_weight,
                                  double weight_N);
};

/// The loads with `r` applied to every sample (r has one entry per track).
GroundLoads registeredLoads(const GroundLoads& loads, const LoadRegistration& r);

/// The registration, the same for every track, that makes the mean pelvis residual moment of a
/// motion vanish: with the residual moments M_f about the centre of mass at the frames
/// (motionResidualsAboutCom's last three columns), the loads' total force F_f and
/// s_f = ΣFy_f / W, the offset d = (dx, 0, dz) and yaw moment m solve
/// mean_f(d × F_f + m s_f ŷ) = mean_f M_f: three linear equations.
LoadRegistration registrationFromMeanResiduals(const GroundLoads& loads, const Eigen::VectorXd& frame_times,
                                               const Eigen::MatrixXd& residual_moments, double weight_N);

/// One registration per track (each foot's plate its own calibration error) fitted to the
/// residual moments' time series: the same three mean equations hold exactly, and among the
/// registrations that satisfy them the one leaving the least squared moment over the frames,
/// Σ_f |M_f − Σ_k (d_k × F_kf + m_k s_kf ŷ)|² (a null-space least-squares problem; tracks the
/// frames cannot tell apart get the minimum-norm share).
LoadRegistration registrationFromResidualSeries(const GroundLoads& loads, const Eigen::VectorXd& frame_times,
                                                const Eigen::MatrixXd& residual_moments, double weight_N);

/// The tilt (TrackRegistration::force_at_weight, nothing else) that zeroes the mean horizontal
/// residual force of a motion: with s_kf = Fy_kf / W, the residual forces R_f (frames x 3,
/// motionResidualsAboutCom's first columns) and `per_track`, mean_f Σ_k s_kf t_k = mean_f R_f
/// holds exactly and, among the t_k that satisfy it, the one leaving the least
/// Σ_f |R_f − Σ_k s_kf t_k|² over the horizontal components is chosen; otherwise one t for all.
LoadRegistration tiltFromResiduals(const GroundLoads& loads, const Eigen::VectorXd& frame_times,
                                   const Eigen::MatrixXd& residual_forces, double weight_N, bool per_track);

/// Everything fixed during one REA run that the right-hand side reads.
struct ClosedLoopModel {
  const model::Model* model = nullptr;
  dynamics::CoordinateReduction reduction;
  Vec3<double> gravity{0.0, -9.80665, 0.0};  ///< model frame: Y up
  GroundLoads loads;
  EstimatedContacts estimated;  ///< unmeasured stances (Eq. 1e); empty: Eq. 1 as in the paper

  ClosedLoopModel(const model::Model& m, GroundLoads l) : model(&m), reduction(m), loads(std::move(l)) {}
  int n() const { return reduction.nReduced(); }
};

/// Preallocated workspace of one right-hand-side evaluation (nothing allocates per call).
template <class S>
struct ClosedLoopWork {
  dynamics::Data<S> data;
  VecX<S> q_full, v_full;
  RootRows<S> A;  ///< root rows in reduced coordinates, 6 x n
  Vec6<S> b;      ///< bias − external, root rows
  Vec6<S> y;      ///< δq̈ = −Aᵀ y
  dynamics::Wrenches<S> wrenches;
  /// Eq. 1e's share of K (zero without an active estimated load): A q̈ + b = D y.
  Mat6<S> D = Mat6<S>::Zero();
  Eigen::Matrix<S, 6, Eigen::Dynamic> F;  ///< D = F Fᵀ (no columns without an active load)
  Vec6<S> Fw = Vec6<S>::Zero();           ///< the estimated loads' root rows: A q̈ + b = Fw
  EstimateState est;                      ///< the estimated loads at the last evaluation

  explicit ClosedLoopWork(const ClosedLoopModel& cl)
      : data(*cl.model),
        q_full(cl.model->nv()),
        v_full(cl.model->nv()),
        A(6, cl.n()),
        wrenches(cl.loads.tracks.size()) {}
};

/// The six root rows in reduced coordinates at time t (ground reactions applied): work.A = A G
/// (6 x n), work.b = bias − external (root rows). What Jets differentiate: with A, b and their
/// derivatives, the elimination's derivative follows in closed form (rolloutRk4WithSensitivities).
template <class S>
void reducedRootRows(const ClosedLoopModel& cl, const model::Parameters<S>& params, double t, const VecX<S>& q,
                     const VecX<S>& v, ClosedLoopWork<S>& work);

/// The closed-loop accelerations q̈ (reduced coordinates) at time t: Eq. 2 for q̈* from the
/// reference `ref` (evaluated at t) and per-coordinate gains, then Eq. 1 with the ground
/// reactions at t (Eq. 1e while an unmeasured stance's estimated load is active). On return work.A, work.b hold the root rows, so A q̈ + b is the residual
/// that remains (rounding level), and work.data the kinematics at q.
template <class S>
void closedLoopAcceleration(const ClosedLoopModel& cl, const model::Parameters<S>& params, double t, const VecX<S>& q,
                            const VecX<S>& v, const CurvePoint& ref, const Eigen::VectorXd& kp,
                            const Eigen::VectorXd& kv, ClosedLoopWork<S>& work, VecX<S>& qdd);

/// The pelvis residual load that a motion given by its curves (Eq. 3, with their analytic q̈')
/// leaves under the loop's loads with the point's parameters, at each of `times`: frames x 6,
/// force then moment about the whole-body centre of mass, lab axes. For the initial (IK)
/// motion it is the inconsistency between kinematics, model and loads that the REA removes.
/// With `with_estimates`, the unmeasured stances' estimated loads (Eq. 1e for the motion's own
/// accelerations) are applied too: what is left is what δq̈ must absorb.
Eigen::MatrixXd motionResidualsAboutCom(const ClosedLoopModel& cl, const TrackedCurves& curves,
                                        const model::Parameters<double>& params, const Eigen::VectorXd& times,
                                        bool with_estimates = true);

/// The six root joints' motion subspaces as rows (world frame at the origin).
template <class S>
Mat6<S> rootSubspaces(const dynamics::Data<S>& data) {
  Mat6<S> St;
  for (int j = 0; j < 6; ++j) St.row(j) = data.Sw[j].transpose();
  return St;
}

/// The pelvis residual load left by q̈ after closedLoopAcceleration: the wrench
/// (dynamics::rootWrench) of A q̈ + b − Fw (the estimated loads' part removed), as |force| (N)
/// and |moment| (N·m).
void residualLoad(const ClosedLoopWork<double>& work, const VecX<double>& qdd, double* force, double* moment);

extern template void reducedRootRows<double>(const ClosedLoopModel&, const model::Parameters<double>&, double,
                                             const VecX<double>&, const VecX<double>&, ClosedLoopWork<double>&);
extern template void reducedRootRows<Jet8>(const ClosedLoopModel&, const model::Parameters<Jet8>&, double,
                                           const VecX<Jet8>&, const VecX<Jet8>&, ClosedLoopWork<Jet8>&);
extern template void closedLoopAcceleration<double>(const ClosedLoopModel&, const model::Parameters<double>&, double,
                                                    const VecX<double>&, const VecX<double>&, const CurvePoint&,
                                                    const Eigen::VectorXd&, const Eigen::VectorXd&,
                                                    ClosedLoopWork<double>&, VecX<double>&);
extern template void closedLoopAcceleration<Jet8>(const ClosedLoopModel&, const model::Parameters<Jet8>&, double,
                                                  const VecX<Jet8>&, const VecX<Jet8>&, const CurvePoint&,
                                                  const Eigen::VectorXd&, const Eigen::VectorXd&, ClosedLoopWork<Jet8>&,
                                                  VecX<Jet8>&);

}  // namespace rea::elim
