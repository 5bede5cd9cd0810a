#pragma once
// Internal pieces of the static calibration (not installed).

#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rea/io/marker_table.hpp"
#include "rea/prep/scale.hpp"

namespace rea::prep::detail {

/// Mean of each marker over the frames in [start, end] (NaN where never present) and the
/// indices of those frames.
struct AveragedFrame {
  Eigen::Matrix3Xd mean;
  std::vector<int> frames;
};
/// Throws ConfigError at `where` (the frames setting) naming the data's time range when no
/// frame lies in [start, end].
AveragedFrame averageFrames(const io::MarkerTable& table, double start_s, double end_s,
                            const std::string& where, const std::string& trial);

/// RMS distance of each marker from its mean over the averaged frames (m; NaN if never seen).
std::vector<double> staticMotion(const io::MarkerTable& table, const AveragedFrame& avg);

/// Measured lengths against the generic model's for the subject's height (de Leva), and joint
/// widths against their bound (see PlausibilityCheck).
std::vector<PlausibilityCheck> plausibilityChecks(const model::SubjectSpec& subject,
                                                  const std::map<std::string, double>& lengths,
                                                  double fraction);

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

}  // namespace rea::prep::detail
