// The REA's built-in synthetic subject: a "true" model (the nominal one with perturbed joint and
// inertial parameters, within the REA's Mod-4 bounds) and walking trials whose ground reactions
// are dynamically consistent with that true model, so the REA must find zero pelvis residual
// with the true parameters and can be scored against them.
//
// Ground reactions. At each force sample the motion (prep::gaitState, the Fourier gait) needs
// the six root generalized forces tau_root = A q̈ + b (no external load), i.e. the lab wrench
// W = rootWrench(tau_root) = [moment about the origin; force]. The ground supplies exactly W,
// shared between the feet by a contact schedule in the gait phase phi (right heel strike at
// phi = 0): right stance [0, 0.5 + ds], left stance [0.5, 1 + ds] (mod 1), ds = 0.12 of double
// support. In double support the leading foot takes alpha of the force, with a cosine ramp
// alpha = s0 + (1 - s0 - s1)(1 - cos(pi u))/2 over u = 0..1 of the double support; s0 (0.15)
// is the share a heel strike takes at once, s1 (0.15) the share the trailing foot drops at its
// toe-off, so every loaded sample is well above the 20 N contact threshold of the trial
// conditioning (which masks loads below it) and the conditioned loads are the generated ones.
// Each foot's centre of pressure is its nominal point (a calcn-fixed point under the midfoot,
// projected on the floor y = 0) plus one offset d = (dx, 0, dz) common to both feet, and each
// foot carries the vertical free moment alpha_i tau_y; dx, dz and tau_y are solved so that the
// loads' moment about the origin equals W's. |d| shows how far the motion's zero-moment point
// is from the nominal foot points (how realistic the COP is).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rea/dynamics/data.hpp"
#include "rea/io/external_loads.hpp"
#include "rea/io/marker_table.hpp"
#include "rea/io/storage.hpp"
#include "rea/model/marker_set.hpp"
#include "rea/model/model.hpp"

namespace rea::prep {

// ------------------------------------------------------------------ the true parameters

/// Perturbation bounds (uniform in ±bound), defaults from the REA's Mod-4 bounds.
struct PerturbationOptions {
  std::uint64_t seed = 2015;
  double mass_frac = 0.05;     ///< each body with mass > 0
  double inertia_frac = 0.05;  ///< each principal (diagonal, body-frame) inertia
  double com_m = 0.003;        ///< centre of mass, per axis
  double joint_xyz_m = 0.003;  ///< origins of `joints`, per axis
  double joint_rpy_deg = 3.0;  ///< origins of `joints`, per angle
  /// The joints whose origin (placing the joint in its parent) is perturbed; names the model
  /// lacks are skipped.
  std::vector<std::string> joints = {"hip_flexion_r", "hip_flexion_l", "knee_angle_r",     "knee_angle_l",
                                     "ankle_angle_r", "ankle_angle_l", "subtalar_angle_r", "subtalar_angle_l"};
};

/// The nominal parameters of `model` perturbed within `options` (deterministic in the seed).
model::Parameters<double> perturbParameters(const model::Model& model, const PerturbationOptions& options = {});

// ------------------------------------------------------------------ ground reactions

struct ContactSchedule {
  double left_strike = 0.5;      ///< phase of the left heel strike
  double double_support = 0.12;  ///< phase length of each double support
  double strike_share = 0.15;    ///< share of the force a foot takes at its heel strike
  /// Share the trailing foot still carries at its toe-off, dropped at once: every loaded
  /// sample stays far above the conditioning's 20 N contact threshold, so no load is masked
  /// and the conditioned trial stays consistent with the true model (a ramp to zero lost the
  /// last ~15 ms of each toe-off, 0.22 mm of marker error with the true model).
  double lift_share = 0.15;
};

/// The right foot's share alpha_R of the ground force at gait phase phi (any real; taken mod 1).
double rightFootShare(double phi, const ContactSchedule& schedule);
/// Whether each foot is in stance at phase phi (right, left).
std::pair<bool, bool> footInStance(double phi, const ContactSchedule& schedule);

/// The lab wrench [moment about the origin; force] the ground must apply for the motion
/// (q, q̇, q̈) of `params`: rootWrench of the root rows A q̈ + b with no external load.
Vec6<double> requiredGroundWrench(const model::Model& model, const model::Parameters<double>& params,
                                  dynamics::Data<double>& data, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                  const Eigen::VectorXd& qdd, const Vec3<double>& gravity);

/// One sample of both feet's loads (index 0 right, 1 left), lab frame.
struct FootLoadSample {
  Vec3<double> force[2], point[2], torque[2];
  Vec3<double> offset = Vec3<double>::Zero();  ///< the common COP offset d
};

/// Splits `wrench` between the feet: right share alpha_r, COPs nominal[i] (y = 0) + d, vertical
/// free moments alpha_i tau_y (see the file comment). Throws std::domain_error unless the
/// vertical force is positive.
FootLoadSample distributeGroundWrench(const Vec6<double>& wrench, const Vec3<double> nominal[2], double alpha_r);

/// max |A q̈ + b| of the root rows with the sample's loads applied to bodies (right, left).
double rootResidualWithLoads(const model::Model& model, const model::Parameters<double>& params,
                             dynamics::Data<double>& data, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                             const Eigen::VectorXd& qdd, const Vec3<double>& gravity, const FootLoadSample& loads,
                             const int bodies[2]);

// ------------------------------------------------------------------ trials

struct ReaTrialOptions {
  std::string name = "walk";
  double speed_m_s = 1.3;
  double period_s = 1.1;  ///< period * rates must be whole numbers of samples
  double lead_s = 0.1;    ///< data before the first right heel strike
  double cycles = 1.6;    ///< data after it, in gait cycles
  double marker_rate_hz = 100.0;
  double force_rate_hz = 1000.0;
  double noise_mm = 1.0;  ///< Gaussian marker noise per axis
  std::uint64_t seed = 1;
  /// The nominal centre-of-pressure point in each calcn frame (the z sign flipped for the
  /// left foot), projected on the floor: under the midfoot, about halfway from the heel marker
  /// to the toe tip of the generated 1.70 m model.
  Vec3<double> cop_in_calcn = Vec3<double>(0.08, 0.0, 0.0);
  std::string right_foot = "calcn_r", left_foot = "calcn_l";
  ContactSchedule schedule;
  Vec3<double> gravity = Vec3<double>(0.0, -9.80665, 0.0);  ///< standard gravity, as the REA uses
};

struct ReaTrial {
  std::string name;
  io::MarkerTable markers;     ///< dynamic markers, m, with noise
  io::GroundReactions loads;   ///< "right" on calcn_r, "left" on calcn_l, lab frame
  io::Storage truth;           ///< true coordinates at the marker frames, degrees
  double heel_strike_s = 0.0;  ///< trial time of the first right heel strike (phi = 0)
  double period_s = 0.0;
  double max_cop_offset_m = 0.0;   ///< largest |d| over the stance samples
  double max_root_residual = 0.0;  ///< largest root residual with the loads applied (N, N m)
};

/// Generates one trial of `truth_model` (the model carrying the true parameters) and the marker
/// set. Throws std::invalid_argument for bad options, std::domain_error when the vertical force
/// is not positive or the loads do not cancel the root residual to 1e-9.
ReaTrial generateReaTrial(const model::Model& truth_model, const model::MarkerSet& set, const ReaTrialOptions& options);

/// The ground reactions as an OpenSim .mot (right: ground_force_v*, ground_force_p*,
/// ground_torque_*; left with prefix 1_) and its ExternalLoads XML text.
io::Storage groundReactionStorage(const ReaTrial& trial);
std::string externalLoadsXml(const ReaTrial& trial, const std::string& mot_file);

/// Writes into dir (created): per trial <name>.trc (mm), <name>_grf.mot, <name>_grf.xml and
/// <name>_truth.mot; true_model.urdf (toUrdf of the true parameters) and
/// truth_parameters.csv (kind, name, parameter, nominal, true). Everything is computed before
/// the first file is written, and each file is written atomically.
void writeReaSubject(const model::Model& nominal, const model::Parameters<double>& truth,
                     const std::vector<ReaTrial>& trials, const std::string& dir);

}  // namespace rea::prep
