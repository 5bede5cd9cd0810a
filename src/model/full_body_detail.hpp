#pragma once
// Internal pieces of the full-body generator (not installed): de Leva anthropometry, the
// OpenSim reference geometry and the per-subject scale factors.

#include <string>

#include <Eigen/Core>

#include "rea/model/full_body_generator.hpp"

namespace rea::model::detail {

/// One row of de Leva 1996 Table 4: mass % of body mass, mean length (mm) of the reference
/// subjects, CM % of length from the first-named endpoint, radii of gyration % of length.
struct DeLevaRow {
  double mass_pct;
  double length_mm;
  double cm_pct;
  double r_sag_pct;
  double r_trans_pct;
  double r_long_pct;
};

struct DeLevaTable {
  double stature_mm;
  DeLevaRow head;         ///< VERT -> CERV
  DeLevaRow upper_trunk;  ///< CERV -> XYPH
  DeLevaRow mid_trunk;    ///< XYPH -> OMPH
  DeLevaRow low_trunk;    ///< OMPH -> MIDH
  DeLevaRow upper_arm;    ///< SJC -> EJC
  DeLevaRow forearm;      ///< EJC -> WJC
  DeLevaRow hand;         ///< WJC -> MET3
  DeLevaRow thigh;        ///< HJC -> KJC
  DeLevaRow shank;        ///< KJC -> AJC
  DeLevaRow foot;         ///< HEEL -> TTIP
};

const DeLevaTable& deLevaTable(Sex sex);

/// Sum of the mass % of all 14 de Leva segments (100.00 male, 99.99 female); masses are
/// divided by it so the model total equals the subject mass exactly.
double deLevaMassPercentSum(const DeLevaTable& t);

/// Collinear mass distribution of a (composite) segment in reference-subject millimetres:
/// mass %, CM position along the axis and radii of gyration about the CM.
struct AxialSegment {
  double mass_pct = 0.0;
  double cm_mm = 0.0;
  double r_sag_mm = 0.0;
  double r_trans_mm = 0.0;
  double r_long_mm = 0.0;
};

/// A de Leva row placed on an axis: `start_mm` is the first-named endpoint, `direction` +1 or
/// -1 the sense from it towards the second endpoint.
AxialSegment placeRow(const DeLevaRow& row, double start_mm, double direction);

/// Parallel-axis combination of collinear segments (long-axis radii add without offsets).
AxialSegment combine(const AxialSegment& a, const AxialSegment& b);

/// Trunk composites, positions in mm above MIDH of the reference subject.
struct TrunkComposites {
  double omph_mm, xyph_mm, cerv_mm, vert_mm;  ///< Landmark heights above MIDH.
  AxialSegment pelvis;                        ///< LPT
  AxialSegment torso;                         ///< MPT + UPT + head (1BJM)
  AxialSegment lower_torso;                   ///< MPT (2BJM)
  AxialSegment upper_torso;                   ///< UPT + head (2BJM)
};
TrunkComposites trunkComposites(const DeLevaTable& t);

/// Forearm + hand composite; positions in mm from EJC along EJC -> WJC.
AxialSegment forearmHandComposite(const DeLevaTable& t);

/// OpenSim Hamner 2010 generic model geometry (body frames, m), treated as a 1.80 m male.
namespace opensim {
inline constexpr double kReferenceHeight = 1.80;
Eigen::Vector3d hipR();            ///< hip_r in pelvis
Eigen::Vector3d kneeR();           ///< tibia origin in femur at knee_angle = 0
Eigen::Vector3d ankleR();          ///< talus origin in tibia
Eigen::Vector3d subtalarR();       ///< calcn origin in talus
Eigen::Vector3d lumbar();          ///< back joint in pelvis
Eigen::Vector3d shoulderR();       ///< acromial_r in torso
Eigen::Vector3d elbowR();          ///< ulna origin in humerus
Eigen::Vector3d radioulnarR();     ///< radius origin in ulna
Eigen::Vector3d wristInRadiusR();  ///< hand origin in radius
Eigen::Vector3d wristInUlnaR();    ///< radioulnar + wrist, hand origin in the ulna frame at q = 0
Eigen::Vector3d heelR();           ///< heel point in calcn (generic heel marker)
Eigen::Vector3d ankleAxisR();
Eigen::Vector3d subtalarAxisR();
Eigen::Vector3d elbowAxisR();
Eigen::Vector3d pelvisCom();
Eigen::Vector3d torsoCom();
Eigen::Vector3d femurCom();
Eigen::Vector3d tibiaCom();
Eigen::Vector3d humerusCom();
Eigen::Vector3d forearmHandCom();  ///< ulna + radius + hand composite, ulna frame
Eigen::Vector3d footCom();         ///< calcn + toes composite, calcn frame
double talusFootMassFraction();    ///< talus / (talus + calcn + toes)
}  // namespace opensim

/// Per-limb scale factors relative to the OpenSim generic model, and the segment lengths (m)
/// they were derived from (de Leva lengths scaled to height, or measured ones).
struct LimbScales {
  double thigh, shank, upper_arm, forearm, foot;
  double thigh_m, shank_m, upper_arm_m, forearm_m, foot_m;
};

/// Per-segment scale factors of the subject relative to the OpenSim generic model.
struct SubjectScales {
  double height_scale;       ///< height / 1.80 m: pelvis, torso, talus/calcn offsets
  double metres_per_ref_mm;  ///< height / de Leva stature / 1000: de Leva mm -> subject m
  LimbScales right, left;
  const LimbScales& limb(bool right_side) const { return right_side ? right : left; }
};
/// Height-based scales with the subject's measured lengths applied per side.
SubjectScales subjectScales(const SubjectSpec& subject);

/// Mirror of a right-side vector for the left side (z negated).
inline Eigen::Vector3d mirrorZ(const Eigen::Vector3d& v) { return {v.x(), v.y(), -v.z()}; }

/// Adds the 41 + 8 markers of the protocol to a description whose links and landmarks are
/// built; `torso_offset` is the origin of `torso` in the 1BJM torso frame (zero for 1BJM).
void addMarkers(FullBodyDescription& d, const SubjectScales& s, const Eigen::Vector3d& torso_offset);

}  // namespace rea::model::detail
