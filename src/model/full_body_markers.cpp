// The 41-marker gait protocol (plus 8 static-only knee/ankle markers) placed on the generated
// model. Initial offsets are OpenSim Hamner subject02_scaled marker locations rescaled from
// subject02's segment scale to ours; a static calibration refines them later.
#include <string>
#include <vector>

#include "full_body_detail.hpp"

namespace rea::model::detail {

namespace {

using Eigen::Vector3d;

// Segment scale factors of OpenSim Hamner subject02_scaled relative to the generic model,
// each the ratio of one joint offset in the two models (OpenSim Hamner 2010 generic model and
// subject02_scaled.osim, opensim-models Pipelines/Hamner).
constexpr double kS2Pelvis = 0.0699812 / 0.0707;                       // hip_r x
constexpr double kS2Torso = 0.408069 / 0.3715;                         // acromial_r y
constexpr double kS2Femur = 0.4185645687013357 / 0.39582069644835033;  // knee_r y at q = 0
constexpr double kS2Tibia = 0.477145 / 0.43;                           // ankle_r y
constexpr double kS2Calcn = 0.19668 / 0.1788;                          // mtp_r x
constexpr double kS2Humerus = 0.271959 / 0.286273;                     // elbow_r y
constexpr double kS2Ulna = 0.0138309 / 0.013007;                       // radioulnar_r y

// subject02 radioulnar_r offset (radius origin in the ulna frame), used to move the wrist
// markers from the radius into the ulna (forearm + hand) frame at q = 0.
const Vector3d kS2RadioulnarR(-0.00715311, -0.0138309, 0.0277352);

struct MarkerDef {
  const char* name;   ///< without the R./L. prefix for sided markers
  const char* body;   ///< base body name; "_r"/"_l" appended for limb bodies
  Vector3d s2_right;  ///< subject02_scaled location (right side), m
  const char* group;
  bool sided;
  bool static_only;
};

// OpenSim Hamner subject02_scaled MarkerSet (right side; the left side is mirrored here).
const std::vector<MarkerDef>& markerDefs() {
  static const std::vector<MarkerDef> defs{
      {"ASIS", "pelvis", {0.0197967, 0.029695, 0.126699}, "pelvis", true, false},
      {"V.Sacral", "pelvis", {-0.158373, 0.0395933, 0.0}, "pelvis", false, false},
      {"Thigh.Upper", "femur", {0.0190343, -0.158619, 0.0676774}, "thigh", true, false},
      {"Thigh.Front", "femur", {0.0105746, -0.317238, 0.0634476}, "thigh", true, false},
      {"Thigh.Rear", "femur", {0.0845968, -0.243216, 0.00497006}, "thigh", true, false},
      {"Shank.Upper", "tibia", {0.0055482, -0.12206, 0.055482}, "shank", true, false},
      {"Shank.Front", "tibia", {0.0221928, -0.388374, 0.055482}, "shank", true, false},
      {"Shank.Rear", "tibia", {0.055482, -0.199735, 0.0}, "shank", true, false},
      {"Heel", "calcn", {-0.022, 0.022, 0.0}, "foot", true, false},
      {"Midfoot.Sup", "calcn", {0.132, 0.044, 0.055}, "foot", true, false},
      {"Midfoot.Lat", "calcn", {0.132, 0.022, 0.055}, "foot", true, false},
      {"Toe.Tip", "calcn", {0.198, 0.033, 0.0}, "foot", true, false},
      {"Toe.Lat", "calcn", {0.154, 0.022, 0.055}, "foot", true, false},
      {"Toe.Med", "calcn", {0.154, 0.022, 0.022}, "foot", true, false},
      {"Sternum", "torso", {0.109844, 0.263625, 0.0}, "trunk", false, false},
      {"Acromium", "torso", {-0.0329531, 0.461343, 0.164766}, "trunk", true, false},
      {"Bicep", "humerus", {-0.038, -0.1425, 0.0}, "arm", true, false},
      {"Elbow", "humerus", {0.0069255, -0.267216, 0.064467}, "arm", true, false},
      {"Wrist.Med", "ulna", kS2RadioulnarR + Vector3d(-0.0162798, -0.247461, -0.0195549), "arm", true, false},
      {"Wrist.Lat", "ulna", kS2RadioulnarR + Vector3d(-0.00336016, -0.237253, 0.0530395), "arm", true, false},
      {"Knee.Lat", "femur", {0.0, -0.427214, 0.052873}, "thigh", true, true},
      {"Knee.Med", "femur", {0.0, -0.427214, -0.052873}, "thigh", true, true},
      {"Ankle.Lat", "tibia", {-0.0055482, -0.454952, 0.0588109}, "shank", true, true},
      {"Ankle.Med", "tibia", {0.00665783, -0.431428, -0.0421663}, "shank", true, true},
  };
  return defs;
}

// Our segment scale divided by subject02's, both relative to the generic model.
double rescale(const std::string& body, const SubjectScales& s, bool right) {
  const LimbScales& l = s.limb(right);
  if (body == "pelvis") return s.height_scale / kS2Pelvis;
  if (body == "torso") return s.height_scale / kS2Torso;
  if (body == "femur") return l.thigh / kS2Femur;
  if (body == "tibia") return l.shank / kS2Tibia;
  if (body == "calcn") return l.foot / kS2Calcn;
  if (body == "humerus") return l.upper_arm / kS2Humerus;
  return l.forearm / kS2Ulna;  // ulna
}

void addScaledMarkers(FullBodyDescription& d, const SubjectScales& s, const Vector3d& torso_offset) {
  for (const MarkerDef& m : markerDefs()) {
    const std::string body(m.body);
    auto place = [&](bool right) {
      Vector3d p = rescale(body, s, right) * m.s2_right;
      if (body == "torso") p -= torso_offset;  // 1BJM torso frame -> torso (upper) frame
      return p;
    };
    if (!m.sided) {
      d.markers.push_back({m.name, body, place(true), m.group, m.static_only});
      continue;
    }
    const bool limb = body != "pelvis" && body != "torso";
    d.markers.push_back({std::string("R.") + m.name, limb ? body + "_r" : body, place(true), m.group, m.static_only});
    d.markers.push_back(
        {std::string("L.") + m.name, limb ? body + "_l" : body, mirrorZ(place(false)), m.group, m.static_only});
  }
}

// Head markers (not in the subject02 set): Top.Head at de Leva's vertex, temples below and in
// front of it. Fractions of the de Leva VERT-CERV head length; plausible placements, not
// measured ones.
void addHeadMarkers(FullBodyDescription& d, const SubjectScales& s) {
  constexpr double kTempleBelow = 0.38;    // ~92 mm for the reference male
  constexpr double kTempleForward = 0.25;  // ~61 mm
  constexpr double kTempleLateral = 0.28;  // ~68 mm
  const double head_m = deLevaTable(d.subject.sex).head.length_mm * s.metres_per_ref_mm;
  const Landmark& vertex = d.landmarks.at("vertex");
  const Vector3d temple = vertex.position + head_m * Vector3d(kTempleForward, -kTempleBelow, kTempleLateral);
  d.markers.push_back({"R.Temple", vertex.body, temple, "trunk", false});
  d.markers.push_back({"L.Temple", vertex.body, mirrorZ(temple), "trunk", false});
  d.markers.push_back({"Top.Head", vertex.body, vertex.position, "trunk", false});
}

}  // namespace

void addMarkers(FullBodyDescription& d, const SubjectScales& s, const Eigen::Vector3d& torso_offset) {
  addScaledMarkers(d, s, torso_offset);
  addHeadMarkers(d, s);
}

}  // namespace rea::model::detail
