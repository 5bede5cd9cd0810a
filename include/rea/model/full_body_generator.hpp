#pragma once
// Full-body gait model generator: the 14-segment (15 with a split back) skeletal model of
// Jackson, Hass & Fregly 2015 (J Biomech Eng 137(11):111002), built for one subject from
// de Leva 1996 (J Biomech 29(9):1223-1230, Table 4) segment parameters and OpenSim Hamner 2010
// generic joint geometry, and written as URDF plus a YAML marker set.
//
// Frames follow OpenSim: X forward, Y up, Z right; every body is aligned with the pelvis at
// q = 0. Joint and coordinate names are OpenSim's (hip_flexion_r, knee_angle_r, ...).
//
// The description (FullBodyDescription) is the single source of both output files; the
// URDF and YAML writers only format it.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace rea::model {

enum class Sex { Male, Female };

enum class BackModel {
  OneJoint,             ///< 1BJM: one lumbar ball joint, 29 DOF.
  TwoJointDependent,    ///< 2BJM-D: lumbar + thoracic (T8-T9), thoracic mimics lumbar, 29 DOF.
  TwoJointIndependent,  ///< 2BJM-I: lumbar + thoracic, both free, 32 DOF.
};

/// Subject-specific dimensions of one side, measured in a static trial (rea_scale). Each value
/// that is set replaces the height-based one; lengths are between the de Leva endpoints (m).
/// Masses keep the de Leva fractions; radii of gyration follow the measured lengths.
struct SideMeasurements {
  std::optional<double> thigh_m;       ///< HJC -> KJC
  std::optional<double> shank_m;       ///< KJC -> AJC
  std::optional<double> foot_m;        ///< heel -> toe tip
  std::optional<double> upper_arm_m;   ///< SJC -> EJC
  std::optional<double> forearm_m;     ///< EJC -> WJC
  std::optional<Eigen::Vector3d> hip;  ///< hip joint centre in the pelvis frame (this side's z sign)
};

struct SubjectMeasurements {
  SideMeasurements right;
  SideMeasurements left;
};

struct SubjectSpec {
  double height_m = 1.70;
  double mass_kg = 69.0;
  Sex sex = Sex::Male;
  BackModel back = BackModel::OneJoint;
  std::string name;              ///< URDF robot name; empty gives a default from the back model.
  SubjectMeasurements measured;  ///< optional overrides of the height-based scaling
};

enum class GeneratedJointType { Revolute, Prismatic };

struct GeneratedJoint {
  std::string name;
  GeneratedJointType type = GeneratedJointType::Revolute;
  std::string parent;
  std::string child;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  ///< In the parent frame; rpy always 0.
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();   ///< Unit, in the joint (= child) frame.
  double lower = 0.0;                                ///< rad or m
  double upper = 0.0;
  std::string mimic;  ///< Name of the joint this one copies (multiplier 1, offset 0), or empty.
};

struct GeneratedLink {
  std::string name;
  bool massive = false;                               ///< false: massless intermediate link of a multi-DOF joint.
  double mass = 0.0;                                  ///< kg
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      ///< In the link frame.
  Eigen::Vector3d inertia = Eigen::Vector3d::Zero();  ///< Principal Ixx Iyy Izz about the COM.
};

struct GeneratedMarker {
  std::string name;
  std::string body;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< In the body frame, m.
  std::string group;                                 ///< pelvis, thigh, shank, foot, arm, trunk
  bool static_only = false;
};

/// A named anatomical point fixed in a body (joint centres, heel, toe tip, wrist, vertex).
struct Landmark {
  std::string body;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
};

struct FullBodyDescription {
  SubjectSpec subject;
  std::vector<GeneratedLink> links;    ///< Parents before children; links[0] is "ground".
  std::vector<GeneratedJoint> joints;  ///< Parents before children.
  std::vector<GeneratedMarker> markers;
  std::map<std::string, Landmark> landmarks;
  /// Segment lengths used for scaling (m): thigh, shank, upper_arm, forearm, foot (right
  /// side), and the same with _r / _l for each side.
  std::map<std::string, double> segment_lengths;
};

/// Builds the model for one subject. Throws std::invalid_argument naming the field when the
/// height (0.5-2.5 m), mass (10-250 kg), name or a measured dimension (a length within 0.5-2x
/// of its height-based value, a hip centre within 0.1 m of it on the correct side) is not
/// plausible.
FullBodyDescription describeFullBody(const SubjectSpec& subject);

/// URDF text of a description (urdfdom-compatible; massless links carry no <inertial>).
std::string toUrdf(const FullBodyDescription& description);

/// YAML marker set of a description; `model_file` is written as the `model:` entry.
std::string toMarkerSetYaml(const FullBodyDescription& description, const std::string& model_file);

/// describeFullBody + toUrdf.
std::string generateFullBodyUrdf(const SubjectSpec& subject);

/// describeFullBody + toMarkerSetYaml; `model_file` defaults to "<name>.urdf".
std::string generateMarkerSetYaml(const SubjectSpec& subject, const std::string& model_file = "");

/// "1bjm", "2bjm-d", "2bjm-i" (case-insensitive); throws std::invalid_argument otherwise.
BackModel parseBackModel(const std::string& text);
/// "male"/"m", "female"/"f" (case-insensitive); throws std::invalid_argument otherwise.
Sex parseSex(const std::string& text);

std::string toString(BackModel back);  ///< "1bjm", "2bjm-d", "2bjm-i"
std::string toString(Sex sex);         ///< "male", "female"

/// The robot name used when SubjectSpec::name is empty, e.g. "rea_1bjm".
std::string defaultModelName(BackModel back);

}  // namespace rea::model
