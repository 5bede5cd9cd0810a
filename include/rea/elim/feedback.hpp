// The REA's feedback law (paper Eq. 2) and its gains (Eq. 4, Mod 3).
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "rea/dynamics/spatial.hpp"
#include "rea/elim/curves.hpp"

namespace rea::elim {

/// The paper's nine position-gain groups (Mod 3): pelvis translations, pelvis rotations, all
/// back rotations, all arm DOFs, the two DOFs of each ankle (four gains), the rest of the lower
/// body. group_of[j] is the group of (reduced) coordinate j.
struct GainGroups {
  std::vector<std::string> names;
  std::vector<int> group_of;
  int size() const { return int(names.size()); }
};

/// Groups coordinates by name: the six root DOFs first (translations, then rotations),
/// lumbar/thoracic/back -> back, arm/elbow/wrist/pro_sup/shoulder -> arms, ankle_angle_r,
/// subtalar_angle_r, ankle_angle_l, subtalar_angle_l each their own, everything else -> lower
/// body.
GainGroups paperGainGroups(const std::vector<std::string>& coordinates);

/// Paper Eq. 4: the velocity gain that makes each feedback loop critically damped.
inline double criticalVelocityGain(double kp) { return 2.0 * std::sqrt(kp); }

/// Paper Eq. 2: desired accelerations q̈* = q̈' + kv (q̇' − q̇) + kp (q' − q), per coordinate,
/// with the reference curves `ref` (Eq. 3) and per-coordinate gains.
template <class S>
void desiredAccelerations(const CurvePoint& ref, const VecX<S>& q, const VecX<S>& v, const Eigen::VectorXd& kp,
                          const Eigen::VectorXd& kv, VecX<S>& qdd) {
  for (int j = 0; j < int(q.size()); ++j) qdd[j] = ref.a[j] + kv[j] * (ref.v[j] - v[j]) + kp[j] * (ref.q[j] - q[j]);
}

}  // namespace rea::elim
