#pragma once
// Internal pieces of the static calibration (not installed).

#include <map>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rea/io/marker_table.hpp"
#include "rea/model/model.hpp"
#include "rea/dynamics/data.hpp"
#include "rea/ik/ik.hpp"
#include "rea/scale/scale.hpp"

namespace rea::prep::detail {

/// Mean of each marker over the frames in [start, end] (NaN where never present) and the
/// indices of those frames.
struct AveragedFrame {
  Eigen::Matrix3Xd mean;
  std::vector<int> frames;
};
/// Throws ConfigError at `where` (the frames setting) naming the data's time range when no
/// frame lies in [start, end].
AveragedFrame averageFrames(const io::MarkerTable& table, double start_s, double end_s, const std::string& where,
                            const std::string& trial);

/// RMS distance of each marker from its mean over the averaged frames (m; NaN if never seen).
std::vector<double> staticMotion(const io::MarkerTable& table, const AveragedFrame& avg);

/// Measured lengths against the generic model's for the subject's height (de Leva), and joint
/// widths against their bound (see PlausibilityCheck).
std::vector<PlausibilityCheck> plausibilityChecks(const model::SubjectSpec& subject,
                                                  const std::map<std::string, double>& lengths, double fraction);

/// What the landmark computation reads: the trial (names) and its averaged frame in world
/// coordinates.
struct LandmarkInput {
  const io::MarkerTable& table;
  Eigen::Matrix3Xd mean;
  std::string trial;
  /// Position of a configured marker; ConfigError at the config line if the trial lacks it.
  Eigen::Vector3d point(const MarkerField& field) const;
};

StaticLandmarks computeLandmarks(const LandmarkInput& in, const ScaleLandmarks& landmarks);
std::map<std::string, double> segmentLengths(const StaticLandmarks& landmarks);

// ------------------------------------------- pieces of the calibration, shared with the motion fit

constexpr const char* kJointCentreGroup = "joint_centre";
constexpr const char* kFootLandmarkGroup = "foot_landmark";

/// A static trial (or a standing span of a motion trial) read, rotated into the model world and
/// averaged over its frames.
struct StaticTrial {
  io::MarkerTable table;
  AveragedFrame avg;
  double heading_deg = 0.0;  ///< as recorded, before turning to face forward
};

void rotateToWorld(io::MarkerTable& table, const Eigen::Matrix3d& R);
/// Mean summed vertical force / g of a static's force file over [start_s, end_s].
double forcePlateMass(const ForcePlateMass& fp, double start_s, double end_s);
/// Turns s (table and mean) about the vertical to face forward when its heading exceeds 45 deg.
void faceForward(StaticTrial& s, const ScaleConfig& c, const std::string& path, std::vector<std::string>& warnings);

/// The pelvis anatomical frame of the prior pelvis markers, in the model's pelvis frame.
PelvisFrame priorPelvisFrame(const model::MarkerSet& set, const ScaleLandmarks& lm);
/// r.lengths and the hip centres of r.landmarks (in its pelvis frame) as model measurements.
model::SubjectMeasurements measuredDimensions(const ScaleResult& r, const PelvisFrame& prior_pelvis);

/// The pose-fit targets: the prior dynamic markers plus virtual joint-centre markers fixed in
/// the model ("@hip_r", ...), their measured positions appended to `mean`.
struct FitTargets {
  model::MarkerSet set;
  std::vector<std::string> names;
  Eigen::Matrix3Xd frame;
};
FitTargets fitTargets(const model::MarkerSet& prior_set, const model::FullBodyDescription& d, const StaticLandmarks& lm,
                      const io::MarkerTable& table, const Eigen::Matrix3Xd& mean);
MarkerWeights fitWeights(const ScaleConfig& c);
/// Offset in its link's frame of a point at `world`, the model at data's pose.
Eigen::Vector3d linkOffset(const model::Model& model, const dynamics::Data<double>& data, const std::string& link,
                           const Eigen::Vector3d& world);

/// Every marker the landmarks name.
std::set<std::string> landmarkMarkers(const ScaleLandmarks& lm);
void listUnusedMarkers(const io::MarkerTable& table, const model::MarkerSet& set, const ScaleConfig& c, ScaleResult& r);
void checkPlausibility(const ScaleConfig& c, ScaleResult& r);

/// The static calibration of `dims` (path: its file, for messages), adding to `r` (whose
/// mass, if already positive, is kept).
ScaleResult calibrateStatic(const ScaleConfig& c, const StaticTrial& dims, const std::string& path, ScaleResult r);

/// How far along a hinge axis the second target of a functional joint lies (m).
constexpr double kAxisTargetM = 0.05;
/// A knee's or ankle's axis in the model (in the proximal body's frame at q = 0), pointing to
/// this side's lateral.
Eigen::Vector3d lateralJointAxis(const model::FullBodyDescription& d, const std::string& joint, const std::string& sx);
/// Functional knee and ankle centres (scale_functional.cpp): for each joint the config marks
/// functional, the centre (points[joint + sx]) and a point kAxisTargetM along its lateral axis
/// (points[joint + "_axis" + sx]) in every frame's landmarks; a row per joint in fit.functional.
void functionalJoints(const io::MarkerTable& table, const std::vector<int>& frames, const ScaleConfig& c,
                      const model::MarkerSet& set, std::vector<StaticLandmarks>& lms, MotionFit& fit);

/// Calibration from c.motion (scale_motion.cpp): a standing span if there is one, else the
/// multi-frame fit.
ScaleResult calibrateFromMotion(const ScaleConfig& c);

}  // namespace rea::prep::detail
