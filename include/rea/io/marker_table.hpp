// MarkerTable: marker trajectories from a TRC or C3D file, always in metres.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace rea::io {

/// Marker positions per frame. Positions are in metres in the lab frame of the source file.
/// A missing sample (blank TRC cell, all-zero TRC marker, C3D residual < 0) is stored as NaN in
/// all three coordinates: NaN here always means "not measured", never "could not parse".
struct MarkerTable {
  std::vector<std::string> names;        ///< one per marker, as in the source file
  Eigen::VectorXd times;                 ///< seconds, one per frame
  double rate = 0.0;                     ///< frames per second
  int firstFrame = 1;                    ///< frame number of the first frame in the source
  std::string sourceUnits = "m";         ///< length unit of the source file ("mm" or "m")
  std::vector<Eigen::Matrix3Xd> frames;  ///< frames[f] is 3 x numMarkers(), metres

  int numFrames() const { return static_cast<int>(frames.size()); }
  int numMarkers() const { return static_cast<int>(names.size()); }
  /// Index of a marker by exact name, or -1.
  int markerIndex(const std::string& name) const;
  /// Trajectory (3 x numFrames) of one marker; throws std::out_of_range for unknown names.
  Eigen::Matrix3Xd trajectory(const std::string& name) const;
  /// True if the marker is missing (NaN) in frame f.
  bool missing(int frame, int marker) const;
  /// Fraction of (frame, marker) samples that are missing, in [0, 1].
  double missingFraction() const;
  /// Number of frames in which the marker is present.
  int presentCount(int marker) const;
};

/// "Subject:ASISr" -> "ASISr" (Vicon prefixes labels with the subject name); other names as is.
std::string withoutSubjectPrefix(const std::string& label);

}  // namespace rea::io
