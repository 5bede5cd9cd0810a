// Builds the full-body description: one function per segment chain. Geometry is the OpenSim
// Hamner 2010 generic model scaled per segment (limbs to de Leva lengths, pelvis, torso and
// talus/calcn offsets with height / 1.80 m); masses, COMs and inertias are de Leva 1996.
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "full_body_detail.hpp"
#include "rea/model/full_body_generator.hpp"

namespace rea::model {

namespace {

using detail::AxialSegment;
using detail::DeLevaRow;
using detail::mirrorZ;
using detail::SubjectScales;
namespace os = detail::opensim;
using Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

enum class Side { Right, Left };

std::string suffix(Side side) { return side == Side::Right ? "_r" : "_l"; }
Vector3d sided(Side side, const Vector3d& right) { return side == Side::Right ? right : mirrorZ(right); }
// Left joint axes of OpenSim: the mirrored right axis, negated, so +q keeps its meaning.
Vector3d sidedAxis(Side side, const Vector3d& right) {
  return side == Side::Right ? right : Vector3d(-right.x(), -right.y(), right.z());
}

struct Context {
  FullBodyDescription& d;
  const SubjectScales& s;
  const detail::DeLevaTable& t;
  double mass_sum_pct;
  Vector3d torso_offset;  ///< Origin of `torso` in the 1BJM torso frame (thoracic joint).
};

double segmentMass(const Context& c, double mass_pct) { return c.d.subject.mass_kg * mass_pct / c.mass_sum_pct; }

void addLink(Context& c, const std::string& name) { c.d.links.push_back({name, false, 0.0, {}, {}}); }

void addBody(Context& c, const std::string& name, double mass, const Vector3d& com, const Vector3d& inertia) {
  c.d.links.push_back({name, true, mass, com, inertia});
}

void addJoint(Context& c, const std::string& name, GeneratedJointType type, const std::string& parent,
              const std::string& child, const Vector3d& origin, const Vector3d& axis, double lower, double upper,
              const std::string& mimic = "") {
  c.d.joints.push_back({name, type, parent, child, origin, axis.normalized(), lower, upper, mimic});
}

// Principal inertias of a segment whose long axis is Y (de Leva axis mapping: sagittal r about
// X, transverse r about Z, longitudinal r about Y), radii in metres.
Vector3d longYInertia(double m, double r_sag, double r_trans, double r_long) {
  return {m * r_sag * r_sag, m * r_long * r_long, m * r_trans * r_trans};
}

// Radii of gyration are % of the segment's own length L (m): measured or height-based.
Vector3d rowInertia(const DeLevaRow& row, double mass, double L) {
  return longYInertia(mass, row.r_sag_pct / 100.0 * L, row.r_trans_pct / 100.0 * L, row.r_long_pct / 100.0 * L);
}

// `k` converts reference-subject mm to subject m (height-based unless a measured length gives it).
Vector3d axialInertia(const AxialSegment& a, double mass, double k) {
  return longYInertia(mass, a.r_sag_mm * k, a.r_trans_mm * k, a.r_long_mm * k);
}

// COM on the segment axis start -> end at `fraction` of its length, plus the component of the
// (scaled) OpenSim COM perpendicular to that axis, which de Leva does not give.
Vector3d axialCom(const Vector3d& start, const Vector3d& end, double fraction, const Vector3d& opensim_com) {
  const Vector3d u = (end - start).normalized();
  const Vector3d rel = opensim_com - start;
  return start + fraction * (end - start) + (rel - rel.dot(u) * u);
}

struct Dof {
  std::string coordinate;  ///< joint / coordinate name
  std::string link_tag;    ///< intermediate link name part
  Vector3d axis;
  double lower_deg, upper_deg;
  std::string mimic;
};

// Three revolute joints parent -> child (Z -> X -> Y body-fixed), massless links between;
// only the first joint has an origin offset.
void addRevoluteTriple(Context& c, const std::string& link_prefix, const std::string& parent, const std::string& child,
                       const Vector3d& origin, const std::array<Dof, 3>& dofs) {
  std::string from = parent;
  for (std::size_t i = 0; i < dofs.size(); ++i) {
    const Dof& dof = dofs[i];
    const std::string to = i + 1 < dofs.size() ? link_prefix + "_" + dof.link_tag + "_link" : child;
    if (i + 1 < dofs.size()) addLink(c, to);
    addJoint(c, dof.coordinate, GeneratedJointType::Revolute, from, to, i == 0 ? origin : Vector3d::Zero(), dof.axis,
             dof.lower_deg * kDeg, dof.upper_deg * kDeg, dof.mimic);
    from = to;
  }
}

void addLandmark(Context& c, const std::string& name, const std::string& body, const Vector3d& p) {
  c.d.landmarks[name] = {body, p};
}

// Ground -> pelvis: three translations then tilt (Z), list (X), rotation (Y), all at the
// ground origin so q is the pelvis pose in ground (OpenSim ground_pelvis).
void addPelvisChain(Context& c) {
  const double kMaxTranslation = 10.0;  // m
  const std::array<std::pair<std::string, Vector3d>, 3> translations{
      {{"pelvis_tx", Vector3d::UnitX()}, {"pelvis_ty", Vector3d::UnitY()}, {"pelvis_tz", Vector3d::UnitZ()}}};
  addLink(c, "ground");
  std::string from = "ground";
  for (const auto& [name, axis] : translations) {
    addLink(c, name + "_link");
    addJoint(c, name, GeneratedJointType::Prismatic, from, name + "_link", Vector3d::Zero(), axis, -kMaxTranslation,
             kMaxTranslation);
    from = name + "_link";
  }
  // Rotation ranges: OpenSim gait2392/Hamner pelvis coordinates (+-90 deg).
  const std::array<std::pair<std::string, Vector3d>, 2> rotations{
      {{"pelvis_tilt", Vector3d::UnitZ()}, {"pelvis_list", Vector3d::UnitX()}}};
  for (const auto& [name, axis] : rotations) {
    addLink(c, name + "_link");
    addJoint(c, name, GeneratedJointType::Revolute, from, name + "_link", Vector3d::Zero(), axis, -90 * kDeg,
             90 * kDeg);
    from = name + "_link";
  }
  addJoint(c, "pelvis_rotation", GeneratedJointType::Revolute, from, "pelvis", Vector3d::Zero(), Vector3d::UnitY(),
           -90 * kDeg, 90 * kDeg);
}

// Pelvis body ~ de Leva lower trunk (LPT); COM on the vertical through MIDH, at de Leva's
// height above it (the OpenSim pelvis COM has the same x as the hip centres).
void addPelvisBody(Context& c, const AxialSegment& lpt) {
  const double hs = c.s.height_scale;
  const Vector3d midh(hs * os::hipR().x(), hs * os::hipR().y(), 0.0);
  const double mass = segmentMass(c, lpt.mass_pct);
  const Vector3d com(hs * os::pelvisCom().x(), midh.y() + lpt.cm_mm * c.s.metres_per_ref_mm, 0.0);
  // Pelvis is inserted right after its joint so links stay in parent-before-child order.
  c.d.links.push_back({"pelvis", true, mass, com, axialInertia(lpt, mass, c.s.metres_per_ref_mm)});
  addLandmark(c, "midh", "pelvis", midh);
  addLandmark(c, "lumbar", "pelvis", hs * os::lumbar());
}

// Talus + calcn. de Leva's foot mass is split: the talus takes OpenSim's talus share of the
// foot complex, the calcn (the de Leva foot, HEEL -> TTIP along X) the rest.
void addFoot(Context& c, Side side) {
  const std::string sx = suffix(side);
  const SubjectScales& s = c.s;
  const detail::LimbScales& l = s.limb(side == Side::Right);
  const double foot_mass = segmentMass(c, c.t.foot.mass_pct);
  const double talus_mass = foot_mass * os::talusFootMassFraction();
  const double calcn_mass = foot_mass - talus_mass;
  const Vector3d subtalar = sided(side, s.height_scale * os::subtalarR());
  // Talus inertia (not in de Leva): a solid sphere whose diameter is the ankle-subtalar
  // distance. OpenSim's 0.001 kg m^2 placeholder would be a 0.1 m radius of gyration.
  const double radius = 0.5 * subtalar.norm();
  const double i_talus = 0.4 * talus_mass * radius * radius;
  addBody(c, "talus" + sx, talus_mass, Vector3d::Zero(), Vector3d::Constant(i_talus));
  addJoint(c, "subtalar_angle" + sx, GeneratedJointType::Revolute, "talus" + sx, "calcn" + sx, subtalar,
           sidedAxis(side, os::subtalarAxisR()), -90 * kDeg, 90 * kDeg);
  addLandmark(c, "subtalar" + sx, "talus" + sx, subtalar);

  const Vector3d heel = sided(side, l.foot * os::heelR());
  const Vector3d toe_tip = heel + l.foot_m * Vector3d::UnitX();
  const DeLevaRow& f = c.t.foot;
  const double L = l.foot_m;
  // Foot long axis is X: Ixx from r_long, Iyy from r_trans, Izz from r_sag (de Leva mapping).
  const Vector3d inertia(calcn_mass * std::pow(f.r_long_pct / 100.0 * L, 2),
                         calcn_mass * std::pow(f.r_trans_pct / 100.0 * L, 2),
                         calcn_mass * std::pow(f.r_sag_pct / 100.0 * L, 2));
  addBody(c, "calcn" + sx, calcn_mass, axialCom(heel, toe_tip, f.cm_pct / 100.0, sided(side, l.foot * os::footCom())),
          inertia);
  addLandmark(c, "heel" + sx, "calcn" + sx, heel);
  addLandmark(c, "toe_tip" + sx, "calcn" + sx, toe_tip);
}

void addLeg(Context& c, Side side) {
  const std::string sx = suffix(side);
  const SubjectScales& s = c.s;
  const detail::LimbScales& l = s.limb(side == Side::Right);
  const double sign = side == Side::Right ? 1.0 : -1.0;
  const SubjectMeasurements& measured = c.d.subject.measured;
  const Vector3d hip =
      (side == Side::Right ? measured.right.hip : measured.left.hip).value_or(sided(side, s.height_scale * os::hipR()));
  // Joint ranges here and below: typical OpenSim gait2392/Hamner coordinate ranges (URDF
  // limits only; nothing in the pipeline enforces them).
  addRevoluteTriple(c, "hip" + sx, "pelvis", "femur" + sx, hip,
                    {{{"hip_flexion" + sx, "flexion", Vector3d::UnitZ(), -30, 120, ""},
                      {"hip_adduction" + sx, "adduction", sign * Vector3d::UnitX(), -30, 30, ""},
                      {"hip_rotation" + sx, "rotation", sign * Vector3d::UnitY(), -40, 40, ""}}});
  addLandmark(c, "hip" + sx, "pelvis", hip);

  const Vector3d knee = sided(side, l.thigh * os::kneeR());
  const double femur_mass = segmentMass(c, c.t.thigh.mass_pct);
  addBody(c, "femur" + sx, femur_mass,
          axialCom(Vector3d::Zero(), knee, c.t.thigh.cm_pct / 100.0, sided(side, l.thigh * os::femurCom())),
          rowInertia(c.t.thigh, femur_mass, l.thigh_m));
  // Knee: pin about Z, tibia origin at its knee_angle = 0 location (spline translation ignored).
  addJoint(c, "knee_angle" + sx, GeneratedJointType::Revolute, "femur" + sx, "tibia" + sx, knee, Vector3d::UnitZ(),
           -120 * kDeg, 10 * kDeg);
  addLandmark(c, "knee" + sx, "femur" + sx, knee);

  const Vector3d ankle = sided(side, l.shank * os::ankleR());
  const double tibia_mass = segmentMass(c, c.t.shank.mass_pct);
  addBody(c, "tibia" + sx, tibia_mass,
          axialCom(Vector3d::Zero(), ankle, c.t.shank.cm_pct / 100.0, sided(side, l.shank * os::tibiaCom())),
          rowInertia(c.t.shank, tibia_mass, l.shank_m));
  addJoint(c, "ankle_angle" + sx, GeneratedJointType::Revolute, "tibia" + sx, "talus" + sx, ankle,
           sidedAxis(side, os::ankleAxisR()), -90 * kDeg, 90 * kDeg);
  addLandmark(c, "ankle" + sx, "tibia" + sx, ankle);
  addFoot(c, side);
}

std::array<Dof, 3> backDofs(const std::string& prefix, const std::string& mimic_prefix) {
  auto mimic = [&](const char* dof) { return mimic_prefix.empty() ? std::string() : mimic_prefix + dof; };
  return {{{prefix + "_extension", "extension", Vector3d::UnitZ(), -90, 90, mimic("_extension")},
           {prefix + "_bending", "bending", Vector3d::UnitX(), -90, 90, mimic("_bending")},
           {prefix + "_rotation", "rotation", Vector3d::UnitY(), -90, 90, mimic("_rotation")}}};
}

// Lumbar joint at the OpenSim back joint (~L4-L5). 1BJM: one torso (MPT + UPT + head). 2BJM:
// lower_torso (~MPT) and a thoracic joint at de Leva's xiphoid height (~T8-T9) on the same
// vertical as the lumbar joint, leading to torso (UPT + head). COM x is OpenSim's torso COM x.
void addTrunk(Context& c, const detail::TrunkComposites& tc) {
  const double hs = c.s.height_scale;
  const Vector3d lumbar = hs * os::lumbar();
  const Vector3d midh = Vector3d(hs * os::hipR().x(), hs * os::hipR().y(), 0.0) - lumbar;
  const double com_x = hs * os::torsoCom().x();
  auto above_midh = [&](double mm) { return midh.y() + mm * c.s.metres_per_ref_mm; };
  const bool split = c.d.subject.back != BackModel::OneJoint;

  addRevoluteTriple(c, "lumbar", "pelvis", split ? "lower_torso" : "torso", lumbar, backDofs("lumbar", ""));
  if (!split) {
    const double m = segmentMass(c, tc.torso.mass_pct);
    addBody(c, "torso", m, {com_x, above_midh(tc.torso.cm_mm), 0.0}, axialInertia(tc.torso, m, c.s.metres_per_ref_mm));
  } else {
    const double m_low = segmentMass(c, tc.lower_torso.mass_pct);
    addBody(c, "lower_torso", m_low, {com_x, above_midh(tc.lower_torso.cm_mm), 0.0},
            axialInertia(tc.lower_torso, m_low, c.s.metres_per_ref_mm));
    c.torso_offset = Vector3d(0.0, above_midh(tc.xyph_mm), 0.0);
    const bool dependent = c.d.subject.back == BackModel::TwoJointDependent;
    addRevoluteTriple(c, "thoracic", "lower_torso", "torso", c.torso_offset,
                      backDofs("thoracic", dependent ? "lumbar" : ""));
    const double m_up = segmentMass(c, tc.upper_torso.mass_pct);
    addBody(c, "torso", m_up, {com_x, above_midh(tc.upper_torso.cm_mm) - c.torso_offset.y(), 0.0},
            axialInertia(tc.upper_torso, m_up, c.s.metres_per_ref_mm));
    addLandmark(c, "thoracic", "lower_torso", c.torso_offset);
  }
  // Vertex above the shoulder joint centres' x (used for the head markers).
  addLandmark(c, "vertex", "torso", Vector3d(hs * os::shoulderR().x(), above_midh(tc.vert_mm), 0.0) - c.torso_offset);
  addLandmark(c, "xyph", "torso", Vector3d(0.0, above_midh(tc.xyph_mm), 0.0) - c.torso_offset);
}

// Shoulder (Z -> X -> Y), elbow pin, forearm + hand as one rigid ulna body (pro/supination and
// wrist locked at 0, so the hand origin is the radioulnar plus the wrist offset).
void addArm(Context& c, Side side) {
  const std::string sx = suffix(side);
  const SubjectScales& s = c.s;
  const detail::LimbScales& l = s.limb(side == Side::Right);
  const double sign = side == Side::Right ? 1.0 : -1.0;
  const Vector3d shoulder = sided(side, s.height_scale * os::shoulderR()) - c.torso_offset;
  addRevoluteTriple(c, "arm" + sx, "torso", "humerus" + sx, shoulder,
                    {{{"arm_flex" + sx, "flex", Vector3d::UnitZ(), -90, 90, ""},
                      {"arm_add" + sx, "add", sign * Vector3d::UnitX(), -120, 90, ""},
                      {"arm_rot" + sx, "rot", sign * Vector3d::UnitY(), -90, 90, ""}}});
  addLandmark(c, "shoulder" + sx, "torso", shoulder);

  const Vector3d elbow = sided(side, l.upper_arm * os::elbowR());
  const double humerus_mass = segmentMass(c, c.t.upper_arm.mass_pct);
  addBody(c, "humerus" + sx, humerus_mass,
          axialCom(Vector3d::Zero(), elbow, c.t.upper_arm.cm_pct / 100.0, sided(side, l.upper_arm * os::humerusCom())),
          rowInertia(c.t.upper_arm, humerus_mass, l.upper_arm_m));
  addJoint(c, "elbow_flex" + sx, GeneratedJointType::Revolute, "humerus" + sx, "ulna" + sx, elbow,
           sidedAxis(side, os::elbowAxisR()), 0 * kDeg, 150 * kDeg);
  addLandmark(c, "elbow" + sx, "humerus" + sx, elbow);

  const Vector3d wrist = sided(side, l.forearm * os::wristInUlnaR());
  const AxialSegment fh = detail::forearmHandComposite(c.t);
  const double ulna_mass = segmentMass(c, fh.mass_pct);
  addBody(c, "ulna" + sx, ulna_mass,
          axialCom(Vector3d::Zero(), wrist, fh.cm_mm / c.t.forearm.length_mm,
                   sided(side, l.forearm * os::forearmHandCom())),
          axialInertia(fh, ulna_mass, l.forearm_m / c.t.forearm.length_mm));
  addLandmark(c, "wrist" + sx, "ulna" + sx, wrist);
  addLandmark(c, "radioulnar" + sx, "ulna" + sx, sided(side, l.forearm * os::radioulnarR()));
}

bool validName(const std::string& name) {
  for (char ch : name) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '_' ||
                    ch == '-' || ch == '.';
    if (!ok) return false;
  }
  return true;
}

// A measured length must lie within 0.5-2x of its height-based value; a hip centre within
// 0.1 m of the height-based one, on its own side of the sagittal plane.
void validateMeasured(const SubjectSpec& subject, Side side) {
  const SideMeasurements& m = side == Side::Right ? subject.measured.right : subject.measured.left;
  SubjectSpec plain = subject;
  plain.measured = {};
  const detail::LimbScales nominal = detail::subjectScales(plain).right;
  const std::string sx = suffix(side);
  auto check = [&](const char* field, const std::optional<double>& v, double nominal_m) {
    if (v && !(std::isfinite(*v) && *v >= 0.5 * nominal_m && *v <= 2.0 * nominal_m)) {
      std::ostringstream msg;
      msg << "measured." << field << sx << " = " << *v << " m is implausible for height " << subject.height_m
          << " m (expected " << 0.5 * nominal_m << "-" << 2.0 * nominal_m << " m)";
      throw std::invalid_argument(msg.str());
    }
  };
  check("thigh_m", m.thigh_m, nominal.thigh_m);
  check("shank_m", m.shank_m, nominal.shank_m);
  check("foot_m", m.foot_m, nominal.foot_m);
  check("upper_arm_m", m.upper_arm_m, nominal.upper_arm_m);
  check("forearm_m", m.forearm_m, nominal.forearm_m);
  if (!m.hip) return;
  const Vector3d expected = sided(side, subject.height_m / os::kReferenceHeight * os::hipR());
  const bool own_side = (side == Side::Right) ? m.hip->z() > 0.0 : m.hip->z() < 0.0;
  if (!m.hip->allFinite() || !own_side || (*m.hip - expected).norm() > 0.1) {
    std::ostringstream msg;
    msg << "measured.hip" << sx << " = (" << m.hip->transpose() << ") m is not a plausible hip centre in "
        << "the pelvis frame (height-based: " << expected.transpose() << ")";
    throw std::invalid_argument(msg.str());
  }
}

std::map<std::string, double> segmentLengths(const SubjectScales& s) {
  std::map<std::string, double> out;
  for (const bool right : {true, false}) {
    const detail::LimbScales& l = s.limb(right);
    const std::string sx = right ? "_r" : "_l";
    const std::map<std::string, double> side{{"thigh", l.thigh_m},
                                             {"shank", l.shank_m},
                                             {"upper_arm", l.upper_arm_m},
                                             {"forearm", l.forearm_m},
                                             {"foot", l.foot_m}};
    for (const auto& [name, value] : side) {
      out[name + sx] = value;
      if (right) out[name] = value;
    }
  }
  return out;
}

void validate(const SubjectSpec& subject) {
  auto check = [](const char* field, double v, double lo, double hi, const char* unit) {
    if (!(std::isfinite(v) && v >= lo && v <= hi)) {
      std::ostringstream msg;
      msg << field << " = " << v << " " << unit << " is outside the plausible range " << lo << "-" << hi << " " << unit;
      throw std::invalid_argument(msg.str());
    }
  };
  check("height_m", subject.height_m, 0.5, 2.5, "m");
  check("mass_kg", subject.mass_kg, 10.0, 250.0, "kg");
  if (!validName(subject.name)) {
    throw std::invalid_argument("name '" + subject.name + "' may contain only letters, digits, '_', '-' and '.'");
  }
  validateMeasured(subject, Side::Right);
  validateMeasured(subject, Side::Left);
}

}  // namespace

FullBodyDescription describeFullBody(const SubjectSpec& subject) {
  validate(subject);
  FullBodyDescription d;
  d.subject = subject;
  if (d.subject.name.empty()) d.subject.name = defaultModelName(subject.back);
  const SubjectScales s = detail::subjectScales(subject);
  const detail::DeLevaTable& t = detail::deLevaTable(subject.sex);
  const detail::TrunkComposites tc = detail::trunkComposites(t);
  Context c{d, s, t, detail::deLevaMassPercentSum(t), Vector3d::Zero()};
  addPelvisChain(c);
  addPelvisBody(c, tc.pelvis);
  addLeg(c, Side::Right);
  addLeg(c, Side::Left);
  addTrunk(c, tc);
  addArm(c, Side::Right);
  addArm(c, Side::Left);
  d.segment_lengths = segmentLengths(s);
  detail::addMarkers(d, s, c.torso_offset);
  return d;
}

std::string defaultModelName(BackModel back) {
  switch (back) {
    case BackModel::OneJoint:
      return "rea_1bjm";
    case BackModel::TwoJointDependent:
      return "rea_2bjm_d";
    case BackModel::TwoJointIndependent:
      return "rea_2bjm_i";
  }
  return "rea";
}

}  // namespace rea::model
