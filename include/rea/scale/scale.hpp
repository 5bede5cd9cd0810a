// Static calibration (rea_scale): from a static standing trial, the subject's joint centres,
// segment lengths and mass; a full-body model generated for those dimensions (de Leva 1996
// masses and inertias); and each marker's offset in its body, from a weighted least-squares
// pose fit of that model to the averaged static frame.
//
// Without a static trial (scale.motion_trial instead of scale.static_trial): a standing span
// found in the motion trial (every marker still for standing_min_s) is used as the static
// trial; without one, the dimensions are the medians over the fitted frames of the per-frame
// landmark lengths (a segment length is invariant over a rigid motion), and the offsets come
// from a multi-frame pose fit in which each marker's body-frame offset is shared by all frames
// (per-frame poses and shared offsets alternated until the offsets settle: each step lowers
// the same weighted least-squares cost).
//
// Which markers define which landmark comes from the config (ScaleConfig), so a trial with
// another lab's marker names works given a marker-set file and a config. All geometry is done
// in the model's world convention (X forward, Y up, Z right); the lab frame of the trial is
// rotated into it first (LabFrame).
//
// Joint centres:
//  * hip: a published regression from the pelvis markers (hipCentreHarrington2007, or
//    hipCentreBell1990) in the pelvis anatomical frame (pelvisAnatomicalFrame);
//  * knee, ankle, wrist: midpoint of the lateral and medial markers (or the lateral marker
//    moved medially by half a configured width);
//  * elbow: midpoint with a medial marker, else the lateral marker moved by half the elbow
//    width towards the shoulder-wrist centre line (without a width: onto that line);
//  * shoulder: the acromion marker plus a configured offset in the pelvis anatomical axes.
#pragma once

#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "rea/config/config.hpp"
#include "rea/config/schema.hpp"
#include "rea/io/marker_table.hpp"
#include "rea/model/full_body_generator.hpp"
#include "rea/model/marker_set.hpp"

namespace rea::prep {

/// Raised for invalid scale input that is not a config error (e.g. a degenerate pelvis).
class ScaleError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A marker name from the config and where it was given ("file:line: key.path"), so a marker
/// missing from the trial is reported against the config line that named it.
struct MarkerField {
  std::string marker;
  std::string where;
  bool given() const { return !marker.empty(); }
};

/// Lateral/medial marker pair of a joint; either medial or width_m must be given (elbow: may
/// have neither, see the file comment). Without a medial marker the knee, ankle and wrist
/// centres lie half the width medial of the lateral marker along the pelvis Z axis.
struct JointMarkers {
  /// A marker that is the joint centre itself (a lab's exported R_KJC, from a functional
  /// calibration): replaces the midpoint; lateral/medial then only give the width, if present.
  MarkerField centre;
  MarkerField lateral;
  MarkerField medial;
  std::optional<double> width_m;  ///< joint width between the marker centres
  /// Knee or ankle of a motion trial (`functional: true`): the hinge axis of the distal
  /// segment's markers relative to the proximal segment's (the marker set's markers on those
  /// bodies), its centre where the model puts the joint on that axis (see scale_functional.cpp).
  bool functional = false;
  std::string functional_where;
};

enum class HipRegression { Harrington2007, Bell1990 };

struct SideLandmarks {
  MarkerField hip_centre;       ///< a hip-centre marker, replacing the regression for this side
  MarkerField shoulder_centre;  ///< a shoulder-centre marker, replacing acromion + offset
  JointMarkers knee, ankle, elbow, wrist;
  MarkerField heel, toe;
  MarkerField acromion;
  /// Shoulder centre minus acromion marker, in the pelvis anatomical axes (anterior, superior,
  /// lateral), m. Default: OpenSim Hamner subject02, acromial_r joint minus R.Acromium marker
  /// in the torso frame (anthropometry.md §3 and §4), rounded to the millimetre.
  Eigen::Vector3d shoulder_offset{0.036, -0.053, 0.022};
};

struct ScaleLandmarks {
  MarkerField right_asis, left_asis;
  MarkerField sacrum;                 ///< or both PSIS
  MarkerField right_psis, left_psis;  ///< their midpoint replaces the sacrum marker
  HipRegression hip_regression = HipRegression::Harrington2007;
  SideLandmarks right, left;
  MarkerField head_top;
};

/// Rotation from the lab frame of the trial into the model world (X forward, Y up, Z right).
struct LabFrame {
  std::string up = "Y";  ///< X, Y, Z, -X, -Y, -Z
  std::string forward = "X";
  Eigen::Matrix3d worldFromLab() const;  ///< throws ScaleError if not orthogonal
};

/// Subject mass from force plates: mean of the summed vertical force columns / g over the
/// averaged time range.
struct ForcePlateMass {
  std::string file;                   ///< .mot/.sto
  std::vector<std::string> vertical;  ///< column labels of the vertical forces (N, up positive)
  double g = 9.80665;
  std::string where;
};

/// Force plates of a motion trial, for the subject's mass by prep::plateMass (the mean vertical
/// force over the samples where every foot the markers put on the ground is on a plate).
struct MotionForces {
  std::string mot;  ///< .mot/.sto, lab frame like the markers
  /// Column prefix -> body: "R_" -> calcn_r reads R_ground_force_v{x,y,z}, R_ground_force_p{x,y,z}
  /// and R_ground_torque_{x,y,z}. Empty: `auto`, every <prefix>ground_force_vx plate of the file,
  /// each contact put on the foot (the marker set's foot markers) over its centre of pressure.
  std::vector<std::pair<std::string, std::string>> loads;
  double cop_threshold_n = 20.0;
  std::string where;
};

/// scale.motion_trial: calibration from a motion trial (see the file comment).
struct MotionTrial {
  std::string markers;                     ///< .trc / .c3d
  std::string where;                       ///< config location of motion_trial.markers
  double start_s = -1e300, end_s = 1e300;  ///< span searched and fitted (frames: {start, end})
  std::string frames_where;
  bool standing_auto = true;        ///< standing: auto (default) | off
  double standing_min_s = 1.0;      ///< shortest still span used as the static
  double standing_motion_mm = 5.0;  ///< stillness: every marker's RMS motion over the span
  int max_frames = 60;              ///< frames of the multi-frame fit, evenly spread over the span
  int iterations = 30;              ///< at most this many pose/offset alternations
  double tolerance_mm = 0.1;        ///< stop once no offset moves more than this
  std::optional<MotionForces> forces;
};

struct ScaleConfig {
  std::string source;        ///< config file
  std::string static_trial;  ///< empty with a motion trial
  std::optional<MotionTrial> motion;
  std::string marker_set;
  model::SubjectSpec subject;     ///< height, sex, back model, name (mass below)
  std::optional<double> mass_kg;  ///< given in the config, else force plates
  std::optional<ForcePlateMass> force_plates;
  LabFrame lab;
  double start_s = -1e300, end_s = 1e300;  ///< time range to average
  std::string frames_where;                ///< config location of `frames` (or `static_trial`)
  /// A second static trial for marker placement (OpenSim's marker placer): the dimensions come
  /// from static_trial, the pose fit and the marker offsets from this one. Empty: the same.
  std::string placement_trial;
  double placement_start_s = -1e300, placement_end_s = 1e300;
  std::string placement_frames_where;
  double placement_warn_mm = 10.0;     ///< marker moved on its segment between the two statics
  double static_motion_warn_mm = 5.0;  ///< RMS marker motion over the averaged frames
  double plausible_fraction = 0.30;    ///< lengths/widths beyond +-30 % of the generic model
  ScaleLandmarks landmarks;
  /// Pose-fit weights: markers (default, per group, per marker) and the virtual joint-centre
  /// markers (hip, knee, knee epicondyles, ankle, heel, toe tip, shoulder, elbow, wrist), which
  /// fix the skeleton.
  double marker_weight = 1.0;
  std::map<std::string, double> group_weights, marker_weights;
  double joint_centre_weight = 100.0;
  /// Weight of the heel and toe-tip targets (the model's foot landmarks at the heel and toe
  /// markers); lower by default because the generic foot shape only approximates the subject's.
  double foot_landmark_weight = 10.0;
  std::string output_urdf, output_markers, output_report;
  /// OpenSim values to print beside the measured ones (key: measurement name, see
  /// ScaleResult::lengths), and where they come from.
  std::map<std::string, double> reference;
  std::string reference_source;
  std::string landmarks_given;  ///< scale.landmarks as written (flow YAML), for --print-config
};

/// Parses the `scale:` section of a run config. Unknown keys, missing fields and bad values
/// throw config::ConfigError naming file:line and the field.
ScaleConfig parseScaleConfig(const config::ConfigNode& root);
ScaleConfig loadScaleConfig(const std::string& path);
/// The `scale:` section's schema (src/scale/scale_config.cpp), its effective section as YAML and
/// its reference table (docs/config.md).
const config::Schema<ScaleConfig>& scaleConfigSchema();
std::string printScaleConfig(const ScaleConfig& c);
std::string scaleConfigMarkdown();

// ------------------------------------------------------------------ landmarks (pure geometry)

/// Pelvis anatomical frame (ISB-like): origin at the ASIS midpoint, Z from left to right ASIS,
/// X anterior (from the sacrum/mid-PSIS towards the ASIS midpoint, orthogonal to Z), Y = Z x X.
struct PelvisFrame {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  ///< columns: X, Y, Z axes in the parent frame
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  double width = 0.0;  ///< |R.ASIS - L.ASIS|, m
  double depth = 0.0;  ///< |ASIS midpoint - sacrum (mid-PSIS)|, m
  Eigen::Vector3d toParent(const Eigen::Vector3d& local) const { return origin + R * local; }
};
PelvisFrame pelvisAnatomicalFrame(const Eigen::Vector3d& right_asis, const Eigen::Vector3d& left_asis,
                                  const Eigen::Vector3d& sacrum);

/// Hip joint centre in the pelvis anatomical frame (m; X anterior, Y superior, Z right), from
/// Harrington ME, Zavatsky AB, Lawson SEM, Yuan Z, Theologis TN (2007), "Prediction of the hip
/// joint centre in adults, children, and patients with cerebral palsy based on magnetic
/// resonance imaging", J Biomech 40(3):595-602, the pelvis width (PW) and depth (PD) equations
/// (mm): x = -0.24 PD - 9.9, y = -0.30 PW - 10.9, z = +-(0.33 PW + 7.3), + for the right hip.
Eigen::Vector3d hipCentreHarrington2007(double pelvis_width_m, double pelvis_depth_m, bool right);

/// Hip joint centre as above from Bell AL, Pedersen DR, Brand RA (1990), "A comparison of the
/// accuracy of several hip center location prediction methods", J Biomech 23(6):617-621:
/// x = -0.19 PW, y = -0.30 PW, z = +-0.36 PW.
Eigen::Vector3d hipCentreBell1990(double pelvis_width_m, bool right);

/// Landmarks of the averaged static frame, model world coordinates (m).
struct StaticLandmarks {
  std::map<std::string, Eigen::Vector3d>
      points;  ///< hip_r, knee_r, ankle_r, heel_r, toe_r, shoulder_r, elbow_r, wrist_r, ..., head_top
  std::map<std::string, double> widths;  ///< knee_r, ankle_r, elbow_r, wrist_r, ...
  PelvisFrame pelvis;
  std::vector<std::string> notes;  ///< how each was obtained, for the report
};

// ------------------------------------------------------------------------------- calibration

struct MarkerResidual {
  std::string name;
  double before = 0.0;          ///< m: scaled model with prior offsets, fitted pose
  double after = 0.0;           ///< m: RMS over the static frames, calibrated model and offsets
  bool virtual_marker = false;  ///< a joint-centre target of the pose fit
};

/// How far a marker's calibrated offset moved on its segment between the dimensions static
/// and the placement static (both pose fits with the same model).
struct PlacementShift {
  std::string name;
  std::string body;
  double shift_m = 0.0;
};

/// A measured length beside the generic model's (de Leva) value for the subject's height, or a
/// joint width beside its bound (twice `fraction` of the generic length of the segment the joint
/// closes: a joint centre that far from its lateral marker is misplaced).
struct PlausibilityCheck {
  std::string name;
  double measured = 0.0, generic = 0.0;  ///< generic: the length, or the width's upper bound
  bool plausible = true;
  bool width = false;
};

/// A length measured in every fitted frame of a motion trial: its median (the value used),
/// quartiles and count.
struct LengthSpread {
  double median = 0.0, q25 = 0.0, q75 = 0.0;
  int frames = 0;
};

/// What a motion-trial calibration used and how well it fitted.
/// A functional hinge (knee or ankle) fitted over the frames of a motion trial.
struct FunctionalJoint {
  std::string joint;                          ///< knee_r, ankle_l, ...
  std::vector<std::string> proximal, distal;  ///< the two clusters' markers
  double residual_m = 0.0;                    ///< RMS distance between the axis point seen from each cluster
  double hinge_ratio = 0.0;                   ///< smallest / second-smallest singular value: 0 = a perfect hinge
  double axis_offset_m =
      0.0;  ///< centre minus anchor along the axis (knee: the hip centre's foot on it; ankle: its point nearest the heel-toe line)
  int frames = 0;
};

struct MotionFit {
  enum class Source { Standing, Motion } source = Source::Motion;
  double span_start = 0.0, span_end = 0.0;      ///< the standing span, or the frames fitted
  std::vector<double> frame_times;              ///< times of the frames fitted (multi-frame fit)
  int frames_skipped = 0;                       ///< frames in the span lacking a landmark marker
  std::map<std::string, LengthSpread> lengths;  ///< per-frame landmark lengths
  int iterations = 0;
  double last_offset_change_m = 0.0;  ///< largest offset change in the last alternation
  bool converged = false;
  std::string standing_note;                ///< the standing search's outcome
  std::map<std::string, double> group_rms;  ///< after: RMS per segment group (reportGroups)
  std::string mass_note;                    ///< plate mass: samples used, stances left out
  std::vector<FunctionalJoint> functional;
};

struct ScaleResult {
  double mass_kg = 0.0;
  std::string mass_source;
  StaticLandmarks landmarks;
  /// thigh_r, shank_r, foot_r, upper_arm_r, forearm_r (and _l), pelvis_width, pelvis_depth,
  /// hip_separation, trunk_height, knee_width_r, ankle_width_r, ... (m)
  std::map<std::string, double> lengths;
  model::FullBodyDescription description;  ///< the subject's model
  std::string urdf;
  model::MarkerSet markers;  ///< calibrated marker set
  std::vector<MarkerResidual> residuals;
  std::vector<std::string> moved, kept;          ///< marker names: offsets re-measured / priors kept
  std::vector<std::string> unused_markers;       ///< static markers neither landmarks nor in the set
  std::vector<PlacementShift> placement_shifts;  ///< empty without a placement trial
  std::vector<PlausibilityCheck> plausibility;
  double heading_deg = 0.0;  ///< subject heading in the static trial, from the configured forward
  int placement_frames = 0;
  std::map<std::string, double> static_motion_mm;  ///< RMS motion per marker, averaged frames
  int frames_averaged = 0;
  int frames_refit = 0;
  std::optional<MotionFit> motion;  ///< set by a motion-trial calibration
  std::vector<std::string> warnings;
};

/// The longest span inside [start, end] over which every marker's RMS motion about its mean
/// stays at most `motion_mm`, if it lasts at least `min_s`; start = end = 0 when none does.
struct StandingSpan {
  double start = 0.0, end = 0.0;
  int frames = 0;
  double worst_mm = 0.0;  ///< largest RMS marker motion over the span
  bool found() const { return frames > 0; }
};
StandingSpan findStandingSpan(const io::MarkerTable& table, double start, double end, double min_s, double motion_mm);

/// Where the calibration's markers came from (static trial, or motion trial), for messages.
std::string calibrationTrial(const ScaleConfig& config);

/// Runs the whole calibration. Throws config::ConfigError (naming the field) for a landmark
/// marker the trial lacks, ScaleError / io::InputError / model::ModelError for bad input.
ScaleResult calibrate(const ScaleConfig& config);

/// The human-readable report (mass and source, landmarks, lengths vs reference, residuals,
/// markers moved / kept).
std::string formatReport(const ScaleConfig& config, const ScaleResult& result);

}  // namespace rea::prep
