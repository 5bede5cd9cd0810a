// Marker set: each marker's body and offset in that body's frame (YAML, as rea_model writes it).
// Static calibration (rea_scale) refines the offsets; IK and the REA read them.
#pragma once

#include <string>
#include <vector>

#include "rea/dynamics/spatial.hpp"
#include "rea/model/model.hpp"

namespace rea::model {

struct MarkerDef {
  std::string name;
  std::string body;                            // URDF link name (may be a link merged into a body)
  Vec3<double> offset = Vec3<double>::Zero();  // m, in the link frame
  std::string group;                           // report group: pelvis, thigh, shank, foot, arm, trunk (inferred
                                               // from the body name when the file gives none)
  bool static_only = false;                    // present only in the static trial (e.g. medial knee markers)
};

struct MarkerSet {
  std::string source;  // file it came from, for messages
  std::string model;   // the URDF it was made for (informational)
  std::vector<MarkerDef> markers;

  /// Index by name, or -1.
  int find(const std::string& name) const;
  /// Throws ModelError naming the file when a marker's body is not a link of `model`.
  void checkAgainst(const Model& model) const;
};

/// Reads a marker-set YAML file: `markers: {NAME: {body: LINK, offset: [x, y, z], group: G,
/// static_only: bool}}`. Throws ModelError naming the file, the marker and the field.
MarkerSet loadMarkerSet(const std::string& path);
/// Writes it (atomically: a temporary file renamed into place).
void saveMarkerSet(const MarkerSet& set, const std::string& path, const std::string& comment = "");

}  // namespace rea::model
