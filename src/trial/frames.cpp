#include "rea/trial/frames.hpp"

#include <Eigen/Geometry>

#include <cctype>
#include <stdexcept>

namespace rea::prep {

Eigen::Vector3d axisVector(const std::string& name) {
  std::string s;
  for (char c : name) s += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  double sign = 1;
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) {
    sign = s[0] == '-' ? -1 : 1;
    s = s.substr(1);
  }
  if (s != "X" && s != "Y" && s != "Z")
    throw std::invalid_argument("expected an axis X, Y or Z with optional sign, got '" + name + "'");
  return sign * Eigen::Vector3d::Unit(s[0] - 'X');
}

Eigen::Matrix3d labToModel(const std::string& up, const std::string& forward) {
  const Eigen::Vector3d u = axisVector(up), f = axisVector(forward);
  if (std::abs(u.dot(f)) > 0.5)
    throw std::invalid_argument("up '" + up + "' and forward '" + forward + "' must be different (orthogonal) axes");
  Eigen::Matrix3d R;
  R.row(0) = f.transpose();           // model X: forward
  R.row(1) = u.transpose();           // model Y: up
  R.row(2) = f.cross(u).transpose();  // model Z: right
  return R;
}

void rotateMarkers(io::MarkerTable& markers, const Eigen::Matrix3d& R) {
  for (auto& frame : markers.frames) frame = R * frame;
}

void rotateGroundReactions(io::GroundReactions& loads, const Eigen::Matrix3d& R) {
  for (auto& load : loads.forces) {
    load.force = R * load.force;
    load.point = R * load.point;
    load.torque = R * load.torque;
  }
}

}  // namespace rea::prep
