// The 1BJM model standing on its right foot (its weight under the heel, constant) and tracking
// a few harmonics from its initial state with kp = 100, kv = 20: a small closed loop for the
// rollout tests (test_elim_cvodes, test_elim_no_alloc).
#pragma once

#include <limits>
#include <string>

#include <Eigen/Core>

#include "rea/model/urdf_loader.hpp"
#include "rea/elim/rollout.hpp"

namespace rea::test {

using ::rea::elim::ClosedLoopModel;
using ::rea::elim::DesignPoint;
using ::rea::elim::GroundLoads;

inline constexpr double kPi = 3.14159265358979323846;

/// The model's weight carried by the right heel, constant over the window; `nan_from` > 0
/// makes the force NaN from that time on.
inline GroundLoads weightOnRightFoot(const ::rea::model::Model& model, double nan_from = 0.0) {
  GroundLoads loads;
  loads.times = Eigen::Vector3d(0.0, nan_from > 0 ? nan_from : 0.5, 1.0);
  GroundLoads::Track track;
  track.name = "right";
  track.link = "calcn_r";
  track.body = model.link("calcn_r").body;
  const int samples = int(loads.times.size());
  track.force = Eigen::Matrix3Xd::Zero(3, samples);
  track.force.row(1).setConstant(model.totalMass() * 9.80665);
  if (nan_from > 0) track.force(1, samples - 1) = std::numeric_limits<double>::quiet_NaN();
  track.point = Eigen::Vector3d(0.05, 0.0, 0.08).replicate(1, samples);
  track.torque = Eigen::Matrix3Xd::Zero(3, samples);
  loads.add(track);
  return loads;
}

/// A shipped model (default 1BJM) standing, tracking a few harmonics from its initial state,
/// kp = 100, kv = 20.
struct Standing {
  explicit Standing(double nan_load_from = 0.0, const std::string& model_file = "rea_1bjm.urdf")
      : model(::rea::model::loadUrdfFile(std::string(REA_SOURCE_DIR) + "/models/" + model_file)),
        cl(model, weightOnRightFoot(model, nan_load_from)) {
    const int n = cl.n();
    point.q0 = Eigen::VectorXd::Zero(n);
    point.v0 = Eigen::VectorXd::Zero(n);
    set(point.q0, "pelvis_ty", 0.95);
    set(point.q0, "hip_flexion_r", 0.15);
    set(point.q0, "knee_angle_r", -0.2);
    set(point.q0, "ankle_angle_r", 0.05);
    set(point.q0, "lumbar_extension", -0.05);
    set(point.q0, "elbow_flex_l", 0.3);
    set(point.v0, "hip_flexion_l", 0.1);
    set(point.v0, "pelvis_tx", 0.05);
    point.curves.omega = 2.0 * kPi;
    point.curves.q0 = point.q0;
    point.curves.v0 = point.v0;
    point.curves.a = Eigen::MatrixXd::Zero(n, ::rea::elim::curveTerms(::rea::elim::kPaperHarmonics));
    point.curves.a(index("hip_flexion_r"), 4) = 3.0;     // cos ωt
    point.curves.a(index("knee_angle_r"), 5) = -4.0;     // sin ωt
    point.curves.a(index("lumbar_extension"), 1) = 0.5;  // t
    point.curves.a(index("arm_flex_r"), 7) = 2.0;        // sin 2ωt
    point.curves.a(index("pelvis_tx"), 6) = 0.3;         // cos 2ωt
    point.kp = Eigen::VectorXd::Constant(n, 100.0);
    point.kv = Eigen::VectorXd::Constant(n, 20.0);
    point.params = model.parameters;
    times = Eigen::VectorXd::LinSpaced(101, 0.0, 1.0);
  }

  int index(const std::string& joint) const { return cl.reduction.reducedIndexOf(model.jointIndex(joint)); }
  void set(Eigen::VectorXd& x, const std::string& joint, double value) const { x[index(joint)] = value; }
  bool isCoordinate(const std::string& name) const {
    for (int j = 0; j < cl.n(); ++j)
      if (model.joints[cl.reduction.independent()[j]].name == name) return true;
    return false;
  }

  ::rea::model::Model model;  // first: cl points at it
  ClosedLoopModel cl;
  DesignPoint point;
  Eigen::VectorXd times;
};

}  // namespace rea::test
