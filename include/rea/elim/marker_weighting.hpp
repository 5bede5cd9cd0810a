// Which measured markers the REA tracks and how strongly (paper Mod 1), in one place: the roles
// markers play (from their group and name), the paper's weights per role, the original REA's
// weights, per-marker overrides, and the rule that keeps every weighted segment observable.
//
// Mod 1 sets the toe weight to 0 (the paper's foot has four markers, three on the hindfoot). On a
// foot with three markers (heel, fifth metatarsal, toe) that leaves two weighted markers, and the
// foot can roll freely about the line through them. So, under Mod 1, every body that carries
// weight keeps at least three non-collinear weighted markers: zero-weight markers of that body
// are promoted, the most spreading first, to `promoted_fraction` of the body's largest weight,
// and every promotion is reported (summary.json `markers`, a warning).
//
// The hindfoot figure (summary.json rms_mm.hindfoot) and its free-body best case use the same
// markers: each foot's markers with a Mod 1 weight above 0, whether or not Mod 1 is on.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "rea/dynamics/spatial.hpp"
#include "rea/model/marker_set.hpp"
#include "rea/model/model.hpp"

namespace rea::elim {

/// One measured marker the REA compares with the model.
struct TrackedMarker {
  std::string name, group;                     ///< group: pelvis, thigh, shank, foot, arm, trunk
  std::string role;                            ///< pelvis, thigh, shank, hindfoot, toe, arm, shoulder, head, trunk
  int column = -1;                             ///< column in the measured table
  int body = -1;                               ///< dynamics body
  std::string link;                            ///< the marker set's body (URDF link)
  Vec3<double> offset = Vec3<double>::Zero();  ///< in the body frame
  double weight = 1.0;                         ///< the weight the run tracks it with; 0: reported, not tracked
  double mod1_weight = 0.0;                    ///< its Mod 1 weight (after promotions), whether Mod 1 is on or not
  std::string weight_source;                   ///< role, original, marker override, promoted
  bool hindfoot = false;                       ///< in its foot's hindfoot figure and best-case cluster
};

/// The weight role of a marker: its group, with the foot split into hindfoot and toe (names
/// containing "Toe"), and the trunk's acromion/shoulder markers as "shoulder" and its head
/// markers (head, temple, vertex, Plug-in-Gait's ?FHD/?BHD) as "head".
std::string markerRole(const model::MarkerDef& def);

/// Marker weights by role (Mod 1) or by body half (original REA), overridable per marker.
struct MarkerWeighting {
  /// Paper, calibration step: hindfoot 100, toe 0, shoulders 10, pelvis 8, thigh 2.8,
  /// shank 1.2, arms 3, trunk 0.2. The head gets the arms' 3, not the trunk's 0.2: the model's
  /// head is rigid on its torso (no neck), so at 0.2 the enhanced REA let the head markers go to
  /// 20-26 mm (IK 9-14, the original REA 11-15) on the treadmill trial and 14-25 mm on the
  /// walking cycle, which is most of what put its all-marker figure above the original REA's.
  std::vector<std::pair<std::string, double>> roles = {{"hindfoot", 100.0}, {"toe", 0.0},   {"shoulder", 10.0},
                                                       {"pelvis", 8.0},     {"thigh", 2.8}, {"shank", 1.2},
                                                       {"arm", 3.0},        {"head", 3.0},  {"trunk", 0.2}};
  /// Remy & Thelen's original REA: lower-body markers 5, the rest 1.
  double original_lower_body = 5.0, original_upper_body = 1.0;
  std::vector<std::pair<std::string, double>> markers;  ///< per-marker overrides (both modes)
  /// Weight of a marker promoted to keep its body's weighted markers non-collinear, as a
  /// fraction of that body's largest weight. 1: a three-marker foot's toe then counts like its
  /// heel (at 0.1 its hindfoot stayed 2.6-2.8 mm above the free-body best case on the opencap
  /// walking cycle, at 1 within 0.7 mm).
  double promoted_fraction = 1.0;

  double weightOf(const model::MarkerDef& def, bool mod1) const;
};

/// A change Mod 1's observability rule made to a marker's weight.
struct WeightPromotion {
  std::string marker, link;
  double from = 0.0, to = 0.0;
};

/// The markers of a run with their weights, and what the observability rule changed.
struct BoundMarkers {
  std::vector<TrackedMarker> markers;
  std::vector<WeightPromotion> promotions;
  std::vector<std::string> warnings;
};

/// Binds every non-static marker of `set` that the trial has (weight 0 ones too, for the
/// report), applies the Mod 1 observability rule to the Mod 1 weights and marks each foot's
/// hindfoot markers. Throws model::ModelError for a body the model lacks, io::InputError when
/// the marker set and the trial share no marker.
BoundMarkers bindMarkers(const model::Model& model, const model::MarkerSet& set,
                         const std::vector<std::string>& trial_names, const MarkerWeighting& weighting, bool mod1);

/// Spread of points about their best-fit line (m): the second singular value of the centred
/// coordinates over √count. Three or more points with a spread above kMinSpread determine a
/// rigid body's orientation.
double lateralSpread(const std::vector<Vec3<double>>& points);
constexpr double kMinSpread = 0.005;

/// Each foot's hindfoot markers, by side: "right_hindfoot" / "left_hindfoot".
std::vector<std::pair<std::string, std::vector<std::string>>> hindfootClusters(
    const std::vector<TrackedMarker>& markers);

}  // namespace rea::elim
