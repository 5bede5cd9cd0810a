// The built-in synthetic subject: trials generated from a model and its marker set, so the
// whole pipeline (rea_scale, rea_ik, and later the REA) runs and can be checked against known
// truth without any outside data.
//
//  * Static trial: a standing pose (arms abducted ~12 deg, elbows slightly flexed, not a
//    T-pose), every marker of the set (static_only ones included), N frames with noise.
//  * Walking trial: a smooth periodic gait, one Fourier series per coordinate in the gait phase
//    phi = t / T (right heel strike at phi = 0); each left-side coordinate is its right-side
//    series half a cycle later. Markers are the forward kinematics of the marker set
//    (static_only markers excluded) plus noise and, optionally, soft-tissue-like low-frequency
//    offsets. The true coordinates are kept for comparison with inverse kinematics.
//
// Gait series, value(phi) = mean + sum_k a_k cos(2 pi k phi) + b_k sin(2 pi k phi), degrees
// for angles (model sign conventions, OpenSim's: knee_angle is negative in flexion,
// ankle_angle positive in dorsiflexion, arm_add negative in abduction); the table is
// gaitSeries() and its ranges are:
//   pelvis_tx       x0 + speed * t + 0.01 m sin(4 pi phi)       (1.3 m/s default)
//   pelvis_ty       standing height - 0.02 m - 0.02 m cos(4 pi phi)  (lowest at double support)
//   pelvis_tz       0.02 m sin(2 pi phi)                          (sway toward the stance leg)
//   pelvis_tilt     -3 + 2 cos(4 pi phi)                          deg
//   pelvis_list     4 sin(2 pi phi)                               deg
//   pelvis_rotation 5 cos(2 pi phi)                               deg (right side forward at HS)
//   hip_flexion     8 + 22 cos + 5 sin                            -14.6 .. +30.6 deg
//   hip_adduction   2 + 4 sin(2 pi phi) - 2 cos(4 pi phi)        deg
//   hip_rotation    -2 + 4 cos(2 pi phi)                          deg
//   knee_angle      -(18.6 + 5 harmonics)                         flexion 2 .. 60 deg: 18 deg
//                                                                 loading peak at phi 0.14,
//                                                                 60 deg swing peak at 0.72
//   ankle_angle     0.55 + 5 harmonics                            -14.6 (push-off, phi 0.65)
//                                                                 .. +9.8 deg (phi 0.48)
//   subtalar_angle  3 sin(2 pi phi) + 1 cos(4 pi phi)             deg
//   lumbar_*        extension 2 cos(4 pi phi) - 2, bending 2 sin(2 pi phi), rotation
//                   -3 cos(2 pi phi) (counter to the pelvis)      deg
//   arm_flex        -15 cos(2 pi phi)                             deg (opposite to the hip)
//   arm_add         -8 + 1 cos(4 pi phi)                          deg
//   arm_rot         2 cos(2 pi phi)                               deg
//   elbow_flex      30 - 10 cos(2 pi phi)                         20 .. 40 deg
// Coordinates the model lacks are skipped; coordinates the table lacks stay at 0.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "rea/io/marker_table.hpp"
#include "rea/io/storage.hpp"
#include "rea/model/marker_set.hpp"
#include "rea/model/model.hpp"

namespace rea::prep {

struct SyntheticOptions {
  double rate_hz = 100.0;
  int static_frames = 100;  ///< 1 s at 100 Hz
  double noise_mm = 1.0;    ///< standard deviation per axis of white Gaussian noise
  std::uint64_t seed = 1;
  double cycles = 2.0;              ///< walking trial length in gait cycles
  double period_s = 1.1;            ///< gait cycle period T
  double speed_m_s = 1.3;           ///< mean forward (model +X) speed
  double arm_abduction_deg = 12.0;  ///< standing pose, both arms
  double static_elbow_deg = 5.0;    ///< standing pose, both elbows
  /// Soft-tissue-like artefact: per marker and axis, a sinusoid of 0.3-1.5 Hz with random
  /// phase and this amplitude (mm), added to the walking trial only. 0 = off.
  double soft_tissue_mm = 0.0;
  double start_x_m = 0.0;  ///< pelvis X at t = 0 of the walking trial
};

/// One term table row: a coordinate's Fourier series in the gait phase.
struct GaitSeries {
  std::string coordinate;       ///< right-side name (or a central one: pelvis_*, lumbar_*)
  double mean = 0.0;            ///< deg for angles, m for translations
  std::vector<double> cos_sin;  ///< a_1, b_1, a_2, b_2, ... (same unit)
  bool angle = true;
};

/// The gait table described in the file comment (right side and central coordinates).
const std::vector<GaitSeries>& gaitSeries();

/// Pelvis height (pelvis_ty) at which the lowest marker of the standing pose is 20 mm above
/// the floor (y = 0).
double standingPelvisHeight(const model::Model& model, const model::MarkerSet& set, const SyntheticOptions& options);

/// Standing pose: everything 0 except the pelvis height (standingPelvisHeight), the arms
/// abducted and the elbows slightly flexed (SyntheticOptions).
Eigen::VectorXd standingPose(const model::Model& model, const model::MarkerSet& set, const SyntheticOptions& options);

/// Gait pose at time t (rad, m) in the model's coordinate order; `standing_height` from
/// standingPelvisHeight.
Eigen::VectorXd gaitPose(const model::Model& model, double t, const SyntheticOptions& options, double standing_height);

/// The gait's coordinates, rates and accelerations at time t: analytic time derivatives of the
/// series gaitPose evaluates (q equals gaitPose's). Periodic in t with period_s except
/// pelvis_tx, which advances speed_m_s * period_s per cycle.
struct GaitState {
  Eigen::VectorXd q, qd, qdd;
};
GaitState gaitState(const model::Model& model, double t, const SyntheticOptions& options, double standing_height);

/// Noise-free world positions (3 x markers) of the named markers at pose q.
Eigen::Matrix3Xd markerPositions(const model::Model& model, const model::MarkerSet& set,
                                 const std::vector<int>& markers, const Eigen::VectorXd& q);

/// Which markers rea_scale reads as landmarks of which joints (the project's marker names and
/// the full-body model's joints by default).
struct LandmarkRules {
  std::string right_asis = "R.ASIS", left_asis = "L.ASIS", sacrum = "V.Sacral";
  /// Used when `sacrum` is empty: the midpoint of the two PSIS markers stands for the sacrum.
  std::string right_psis, left_psis;
  std::string right_hip_joint = "hip_flexion_r", left_hip_joint = "hip_flexion_l";
  struct Pair {
    std::string lateral, medial, joint;  ///< markers whose midpoint is the joint's origin
    /// Without a medial marker (medial empty): the lateral marker lies half this width lateral
    /// (body +Z for a joint named *_r, -Z for *_l) of the joint's origin.
    double width_m = 0.0;
  };
  std::vector<Pair> pairs = {{"R.Knee.Lat", "R.Knee.Med", "knee_angle_r", 0.0},
                             {"L.Knee.Lat", "L.Knee.Med", "knee_angle_l", 0.0},
                             {"R.Ankle.Lat", "R.Ankle.Med", "ankle_angle_r", 0.0},
                             {"L.Ankle.Lat", "L.Ankle.Med", "ankle_angle_l", 0.0}};
  struct Foot {
    std::string heel, toe;  ///< rea_scale's foot landmarks: the model's toe tip = heel + length * X
  };
  std::vector<Foot> feet = {{"R.Heel", "R.Toe.Tip"}, {"L.Heel", "L.Toe.Tip"}};
};

struct ScaleLandmarks;

/// The rules a `scale:` config's landmarks imply (its marker names; knee and ankle pairs or
/// lateral markers with width_m; sacrum or PSIS), for alignLandmarks. Throws
/// std::invalid_argument for a hip regression other than Harrington et al. 2007, the one
/// alignLandmarks inverts.
LandmarkRules landmarkRules(const ScaleLandmarks& landmarks);

/// The synthetic subject's own marker set: `set` with the landmark markers moved so that
/// rea_scale's rules find this model's joints exactly. The generic marker set follows OpenSim's
/// placement, whose malleolus markers sit about 30 mm above the model's talocrural joint and
/// whose pelvis markers put Harrington's hip centres about 30 mm anterior of the model's hips;
/// a subject generated with those markers could not be recovered by any calibration. Moves:
///  * each lateral/medial pair rigidly, so its midpoint is the joint's origin (knee, ankle);
///    a lateral marker without a medial one to half its width lateral of the joint's origin;
///  * each toe marker onto the line through the heel marker along its body's X axis (keeping
///    its distance from the heel), since rea_scale models the toe tip there: the generic
///    Toe.Tip marker sits 9 mm above that line, which would tilt the calibrated foot by 3 deg;
///  * the ASIS markers apart or together (about their midpoint) until Harrington et al. 2007
///    gives the model's hip separation, then all pelvis markers (ASIS and sacrum or both PSIS)
///    together until it gives the model's hip centres.
/// Markers or joints a rule names that the set or model lacks leave that rule unapplied.
/// `moved_mm` receives, per moved marker, how far it moved.
model::MarkerSet alignLandmarks(const model::Model& model, const model::MarkerSet& set, const LandmarkRules& rules = {},
                                std::vector<std::pair<std::string, double>>* moved_mm = nullptr);

struct SyntheticTrials {
  io::MarkerTable static_trial;  ///< all markers, m
  io::MarkerTable walk;          ///< dynamic markers only, m
  Eigen::VectorXd static_q;      ///< true standing pose (rad, m)
  io::Storage truth;             ///< true walking coordinates, degrees for revolute ones
};

/// The standing trial alone (every marker, the noise of `options.seed`): generateSyntheticTrials's
/// static_trial without the walking one.
io::MarkerTable syntheticStaticTrial(const model::Model& model, const model::MarkerSet& set,
                                     const SyntheticOptions& options);

/// Generates both trials. Throws model::ModelError when a marker's body is not in the model.
SyntheticTrials generateSyntheticTrials(const model::Model& model, const model::MarkerSet& set,
                                        const SyntheticOptions& options);

/// Writes dir/static.trc, dir/walk.trc (mm) and dir/walk_truth.mot (creates dir).
void writeSyntheticTrials(const SyntheticTrials& trials, const std::string& dir);

// ------------------------------------------------------------------ comparing .mot files

struct CoordinateDifference {
  std::string coordinate;
  bool rotational = true;  ///< rms/max in degrees; otherwise in mm
  double rms = 0.0;
  double max = 0.0;
  double mean = 0.0;  ///< estimate - truth, mean (a constant offset shows here)
  int samples = 0;
};

/// Compares the columns two storages share over the estimate's times that lie within the
/// truth's time range (the truth is linearly interpolated to them). A column is translational
/// when `translational` lists it or, when that list is empty, when its name ends in _tx, _ty
/// or _tz; rotational columns are compared in degrees (converted when a file is in radians),
/// translational ones in mm. Throws io::InputError when no column or no time is shared.
std::vector<CoordinateDifference> compareStorages(const io::Storage& truth, const io::Storage& estimate,
                                                  const std::vector<std::string>& translational = {});

/// A table of the differences, one line per coordinate, plus the RMS over the rotational ones.
std::string formatDifferences(const std::vector<CoordinateDifference>& diffs);

}  // namespace rea::prep
