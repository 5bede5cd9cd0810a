#include "rea/trial/heading.hpp"

#include <cmath>
#include <cstdio>

namespace rea::prep {

namespace {

std::string degrees(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f deg", v);
  return buf;
}

double angleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double c = a.normalized().dot(b.normalized());
  return std::acos(std::max(-1.0, std::min(1.0, c))) * 180.0 / M_PI;
}

}  // namespace

double headingDeg(const Eigen::Vector3d& anterior) { return std::atan2(-anterior.z(), anterior.x()) * 180.0 / M_PI; }

std::string labAxisOf(const Eigen::Vector3d& direction, const Eigen::Matrix3d& lab_to_model) {
  const Eigen::Vector3d lab = lab_to_model.transpose() * direction;
  Eigen::Index k = 0;
  lab.cwiseAbs().maxCoeff(&k);
  return std::string(lab[k] < 0 ? "-" : "") + "XYZ"[k];  // as lab_frame spells axes
}

std::string headingWarning(const std::string& what, const Eigen::Vector3d& anterior,
                           const Eigen::Matrix3d& lab_to_model) {
  const Eigen::Vector3d horizontal(anterior.x(), 0.0, anterior.z());
  if (horizontal.norm() < 1e-9) return what + ": the pelvis's anterior axis is vertical; heading unknown";
  const double h = headingDeg(horizontal);
  if (std::abs(h) <= kHeadingWarnDeg) return "";
  return what + ": the subject faces lab " + labAxisOf(horizontal, lab_to_model) + " (heading " + degrees(h) +
         " from the configured forward axis " + labAxisOf(Eigen::Vector3d::UnitX(), lab_to_model) +
         ", from the pelvis markers); if the subject walks that way, set lab_frame.forward: " +
         labAxisOf(horizontal, lab_to_model);
}

std::string upWarning(const std::string& what, const Eigen::Vector3d& up, const Eigen::Matrix3d& lab_to_model) {
  if (!(up.norm() > 0)) return "";
  const double a = angleDeg(up, Eigen::Vector3d::UnitY());
  if (a <= kHeadingWarnDeg) return "";
  return what + " points along lab " + labAxisOf(up, lab_to_model) + ", " + degrees(a) +
         " from the configured up axis " + labAxisOf(Eigen::Vector3d::UnitY(), lab_to_model) +
         "; the data suggest lab_frame.up: " + labAxisOf(up, lab_to_model);
}

}  // namespace rea::prep
