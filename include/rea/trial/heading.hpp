// Which way the subject faces, by one rule for every command (rea_scale, rea_ik): the heading
// is the horizontal direction (model X-Z plane) of the pelvis's anterior axis, measured from
// model +X, which is the configured lab `forward` axis. rea_scale takes the anterior axis from
// the pelvis landmarks (ASIS midpoint minus sacrum / mid-PSIS), rea_ik from a rigid fit of the
// marker set's pelvis markers to the first frame. Calibration does not depend on the heading;
// IK tolerates it (the first frame tries four headings) but coordinates with limits
// (pelvis_rotation) and the report's walking direction assume it. More than 45 deg off gives a
// warning naming the lab axis the subject faces.
#pragma once

#include <Eigen/Core>

#include <string>

namespace rea::prep {

constexpr double kHeadingWarnDeg = 45.0;

/// Heading of an anterior direction in the model frame, degrees in (-180, 180]; positive turns
/// from +X towards -Z (a right-handed turn about +Y, the up axis).
double headingDeg(const Eigen::Vector3d& anterior_model);

/// The signed lab axis ("X", "-Z", ... as lab_frame spells them) closest to a model-frame direction; lab_to_model maps
/// lab coordinates to model coordinates.
std::string labAxisOf(const Eigen::Vector3d& direction_model, const Eigen::Matrix3d& lab_to_model);

/// A warning (or "") when the subject in `what` faces more than 45 deg from the configured
/// forward axis: says the heading and which lab axis the subject faces.
std::string headingWarning(const std::string& what, const Eigen::Vector3d& anterior_model,
                           const Eigen::Matrix3d& lab_to_model);

/// A warning (or "") when a direction that should point up (`what`: e.g. the pelvis superior
/// axis, the mean ground reaction) is more than 45 deg from model +Y: names the lab axis it
/// points along, i.e. what lab_frame.up the data suggest.
std::string upWarning(const std::string& what, const Eigen::Vector3d& up_model, const Eigen::Matrix3d& lab_to_model);

}  // namespace rea::prep
