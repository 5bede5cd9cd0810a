// The REA's design vector: one object names every variable (group, coordinate or body, offset,
// initial value, bounds, scale) and maps a vector to what the closed loop reads: initial state,
// tracked curves (Eq. 3), gains (Eq. 4) and model Parameters<S> (Mod 4).
//
// Groups, in vector order (each behind its switch):
//   initial_q, initial_v        always (the original REA: 2n variables, 58 for 1BJM)
//   curves                      Mod 2: 4 + 2H coefficients per coordinate (Eq. 3; the paper's
//                               H = 8: 20), in an orthonormalized basis (see curveBasisChange)
//   gains                       Mod 3: nine position gains kp (kv = 2√kp, Eq. 4)
//   mass, inertia, com          Mod 4: every body with mass: mass, the three principal (body
//                               frame diagonal) moments about the COM, COM position
//   joint_position,             Mod 4: origin xyz and rpy of the configured lower-body joints
//   joint_orientation
// A joint orientation variable rotates the joint's frame in its parent body: the joint axis in
// the parent and, rigidly with it, everything distal (child markers, centres of mass, distal
// joints). With Mod 4's hold_total_mass the dynamics read masses rescaled to the subject's mass
// (m_i · M / Σm), which holds the total exactly while the ratios stay free.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "rea/dynamics/coupling.hpp"
#include "rea/model/model.hpp"
#include "rea/elim/curves.hpp"
#include "rea/elim/feedback.hpp"

namespace rea::elim {

enum class VarGroup { InitialQ, InitialV, Curve, Gain, Mass, Inertia, Com, JointPosition, JointOrientation };
constexpr int kVarGroups = 9;
const char* groupName(VarGroup g);

/// The paper's four modifications (Table 3), each a switch.
struct ModSwitches {
  bool weights = false;     ///< Mod 1: the calibration marker weights (else 5 lower body, 1 rest)
  bool curves = false;      ///< Mod 2: tracked-curve coefficients are design variables
  bool gains = false;       ///< Mod 3: nine position gains are design variables
  bool parameters = false;  ///< Mod 4: joint and inertial parameters are design variables
  /// "1234", "12", ... or "none" (the original REA).
  std::string label() const;
  /// Parses "1234", "0" or "none"; throws std::invalid_argument otherwise.
  static ModSwitches parse(const std::string& text);
};

struct GainOptions {
  double fixed_kp = 100.0, fixed_kv = 20.0;  ///< original REA (Remy & Thelen 2009)
  double initial_kp = 100.0;                 ///< Mod 3 initial value (paper)
  double lower_kp = 1.0, upper_kp = 10000.0;
};

struct Mod4Options {
  double mass_fraction = 0.10;                        ///< paper: masses within ±10 %
  double inertia_fraction = 0.10;                     ///< paper: inertias within ±10 %
  double com_m = 0.005;                               ///< paper: COM within ±5 mm
  double joint_position_m = 0.005;                    ///< paper: joint positions within ±5 mm
  double joint_orientation_rad = 5.0 * M_PI / 180.0;  ///< paper: ±5°
  std::vector<std::string> joints = {"hip_flexion_r", "knee_angle_r", "ankle_angle_r", "subtalar_angle_r",
                                     "hip_flexion_l", "knee_angle_l", "ankle_angle_l", "subtalar_angle_l"};
  /// Where a config named `joints` (file:line: key): then each must be a joint of the model;
  /// empty (the paper's default list) lets a model without some of them go without.
  std::string joints_where;
  bool hold_total_mass = false;
  double total_mass_kg = 0.0;  ///< with hold_total_mass; 0: the model's own total
};

struct DesignVariable {
  VarGroup group;
  std::string name;  ///< e.g. "q0:hip_flexion_r", "a7:knee_angle_r", "mass:femur_r"
  int index = -1;    ///< coordinate (reduced), gain group, or flat parameter index
  double initial = 0.0, lower = -1e300, upper = 1e300;
  double scale = 1.0;  ///< the optimizer works on value / scale
  /// The optimizer works on log(value) instead (positive bounds): Mod 3's gains, whose effect
  /// is relative (a step from 100 to 200 does what one from 1000 to 2000 does); in linear
  /// steps the noise-free synthetic solve crawled for a hundred iterations as gains wandered
  /// over three decades.
  bool logarithmic = false;
};

/// The values the closed loop reads, as scattered from a design vector.
struct DesignPoint {
  Eigen::VectorXd q0, v0;  ///< initial state, reduced coordinates
  TrackedCurves curves;
  Eigen::VectorXd kp, kv;  ///< per reduced coordinate
  model::Parameters<double> params;
};

/// The change of basis that makes the curve variables of a coordinate orthonormal in their
/// effect on q' at the frames: the Eq. 3 terms' double integrals Φ2 are nearly collinear over
/// one window (t⁴/12 and the first harmonics, for example), which leaves Gauss–Newton with
/// directions it can barely tell apart and Levenberg–Marquardt crawling along them. With the
/// SVD Φ2(frames) = U Σ Vᵀ, B = V Σ⁻¹ (singular values floored at 1e-9 of the largest): the same
/// span, the same optimum, a well-conditioned Hessian block.
Eigen::MatrixXd curveBasisChange(const Eigen::VectorXd& frame_times, double omega, int harmonics);

class DesignLayout {
 public:
  /// `initial` supplies the fixed values of groups that are switched off (its curves, the
  /// model's parameters) and the initial values of those that are on.
  /// With `curve_frames` (the frame times), the curve variables are coordinates c_j in the
  /// basis curveBasisChange gives (a_j = B c_j); without, the paper's a_j themselves.
  DesignLayout(const model::Model& model, const dynamics::CoordinateReduction& reduction, const ModSwitches& mods,
               const GainGroups& gains, const GainOptions& gain_options, const Mod4Options& mod4,
               const DesignPoint& initial, const Eigen::VectorXd& curve_frames = Eigen::VectorXd());
  /// B (20 x 20): the curve variables' basis, a_j = B c_j (identity without curve frames).
  const Eigen::MatrixXd& curveBasis() const { return curve_basis_; }

  int size() const { return int(vars_.size()); }
  int offset(VarGroup g) const { return offset_[int(g)]; }
  int count(VarGroup g) const { return count_[int(g)]; }
  /// First model-parameter variable and how many there are (Mod 4 groups, contiguous).
  int paramOffset() const { return offset(VarGroup::Mass); }
  int paramCount() const { return size() - paramOffset(); }
  const std::vector<DesignVariable>& variables() const { return vars_; }
  const ModSwitches& mods() const { return mods_; }
  const GainGroups& gainGroups() const { return gains_; }
  Eigen::VectorXd initialVector() const;
  /// The total mass the dynamics read with Mod 4's hold_total_mass, else 0.
  double heldTotalMass() const { return mod4_.hold_total_mass ? total_mass_ : 0.0; }

  /// Scatters a design vector into the values the closed loop reads.
  void scatter(const Eigen::VectorXd& p, DesignPoint& out) const;
  /// Model parameters from the paramCount() parameter variables `p` (any Scalar, so Jets
  /// seeded here give ∂/∂π). `flat` is a workspace (resized once).
  template <class S>
  void scatterParameters(const S* p, std::vector<S>& flat, model::Parameters<S>& out) const;

  /// "design variables: 866 = initial_q 29 + ..." and one line per group.
  std::string summary() const;
  /// Number of design variables per group name (for summary.json).
  std::vector<std::pair<std::string, int>> counts() const;

 private:
  void add(VarGroup g, std::string name, int index, double initial, double lower, double upper, double scale,
           bool logarithmic = false);

  const model::Model& model_;
  ModSwitches mods_;
  GainGroups gains_;
  GainOptions gain_options_;
  Mod4Options mod4_;
  DesignPoint base_;
  std::vector<double> base_flat_;
  Eigen::MatrixXd curve_basis_;
  std::vector<int> mass_bodies_;  ///< bodies whose masses the total-mass hold rescales
  double total_mass_ = 0.0;
  std::vector<DesignVariable> vars_;
  int offset_[kVarGroups] = {};
  int count_[kVarGroups] = {};
};

template <class S>
void DesignLayout::scatterParameters(const S* p, std::vector<S>& flat, model::Parameters<S>& out) const {
  const int n = model_.nv();
  flat.resize(base_flat_.size());
  for (size_t i = 0; i < base_flat_.size(); ++i) flat[i] = S(base_flat_[i]);
  const int p0 = paramOffset();
  for (int k = 0; k < paramCount(); ++k) flat[vars_[p0 + k].index] = p[k];
  if (mod4_.hold_total_mass && !mass_bodies_.empty()) {
    S sum(0.0);
    for (int b : mass_bodies_) sum += flat[model::Parameters<S>::bodyOffsetFor(n, b)];
    const S factor = S(total_mass_) / sum;
    for (int b : mass_bodies_) flat[model::Parameters<S>::bodyOffsetFor(n, b)] *= factor;
  }
  out.joints.resize(n);
  out.bodies.resize(n);
  for (int i = 0; i < n; ++i) {
    const S* o = flat.data() + model::Parameters<S>::jointOffset(i);
    out.joints[i].set(Vec3<S>(o[0], o[1], o[2]), Vec3<S>(o[3], o[4], o[5]));
  }
  for (int i = 0; i < n; ++i) {
    const S* o = flat.data() + model::Parameters<S>::bodyOffsetFor(n, i);
    Mat3<S> I;
    I << o[4], o[7], o[8], o[7], o[5], o[9], o[8], o[9], o[6];
    out.bodies[i].set(o[0], Vec3<S>(o[1], o[2], o[3]), I);
  }
}

}  // namespace rea::elim
