// Inverse kinematics over a whole trial, its error statistics per segment group, the free-body
// best case for marker clusters, and the files a biomechanist opens afterwards (.mot for the
// OpenSim GUI, per-frame marker errors as CSV, model markers as .trc, a text report).
#pragma once

#include <string>
#include <vector>

#include "rea/io/marker_table.hpp"
#include "rea/ik/ik.hpp"

namespace rea::prep {

struct IkSequence {
  std::vector<std::string> coordinates;  // model coordinate names
  std::vector<bool> rotational;          // revolute coordinates (degrees in .mot)
  Eigen::VectorXd times;
  Eigen::MatrixXd q;                 // frames x coordinates (rad, m)
  std::vector<std::string> markers;  // tracked markers
  std::vector<std::string> groups;   // their segment groups
  Eigen::MatrixXd errors;            // frames x markers, m (NaN: missing)
  Eigen::MatrixXd model_markers;     // frames x 3·markers, m (lab frame)
  int unconverged_frames = 0;
};

/// Solves every frame, warm-starting from the previous one (the first from scratch).
IkSequence solveSequence(const FrameIk& ik, const io::MarkerTable& table);

/// The same, each frame warm-started from `warm`'s solution of that frame instead (a previous
/// pass over the same table, e.g. before refining marker offsets): no heading search, and the
/// start is already near the answer. Falls back to the overload above if `warm` is null or has
/// another number of frames.
IkSequence solveSequence(const FrameIk& ik, const io::MarkerTable& table, const IkSequence* warm);

/// `seq` with its marker errors measured against `table` instead (the same frames; markers
/// matched by name; NaN where the table lacks or misses a marker): e.g. the unfiltered markers.
IkSequence errorsAgainst(const IkSequence& seq, const io::MarkerTable& table);

/// RMS and maximum marker distance error of one set of markers over a trial.
struct ErrorStats {
  double rms = 0.0;              // over all present (frame, marker) samples, m
  double max = 0.0;              // largest single marker error, m
  double worst_frame_rms = 0.0;  // largest per-frame RMS, m
  int samples = 0;
};

/// Segment groups of the report, in order: pelvis, thigh, shank, foot, arm, trunk,
/// leg (= pelvis + thigh + shank + foot), all.
std::vector<std::string> reportGroups();
/// Statistics of the markers in `group` ("leg" and "all" are unions); samples = 0 if none.
ErrorStats groupStats(const IkSequence& seq, const std::string& group);
/// Statistics of the named markers.
ErrorStats markerStats(const IkSequence& seq, const std::vector<std::string>& names);

/// Per-frame errors (frames x names) when the named markers of one body are fitted as an
/// isolated free rigid body to the measurements (Söderkvist & Wedin), using the marker set's
/// offsets as the body-fixed geometry: the best any model could track them.
Eigen::MatrixXd freeBodyErrors(const FrameIk& ik, const io::MarkerTable& table, const std::vector<std::string>& names);
ErrorStats statsOf(const Eigen::MatrixXd& errors);

/// Re-estimates the body-frame offsets of the named markers from a solved trial: with the body
/// poses fixed, the least-squares offset is the mean over present frames of R_bᵀ (x − p_b).
/// For markers whose static-trial placement does not represent the motion (acromion markers
/// over a scapula that a T-pose static trial elevates). Throws ModelError for unknown names.
model::MarkerSet refineMarkerOffsets(const model::Model& model, const model::MarkerSet& set, const IkSequence& seq,
                                     const io::MarkerTable& table, const std::vector<std::string>& names);

/// Writes q as an OpenSim .mot (rotational coordinates in degrees), atomically.
/// `program` names the command that wrote it (the storage's first header line).
void writeIkMot(const IkSequence& seq, const std::string& path, const std::string& program = "rea_ik");
/// Writes per-frame marker errors (mm) as CSV: time, one column per marker, frame RMS, max.
void writeIkErrorsCsv(const IkSequence& seq, const std::string& path);
/// Writes the model's marker trajectories as .trc (mm), atomically.
void writeModelMarkersTrc(const IkSequence& seq, double rate, const std::string& path);

/// Coordinates the initial motion leaves without values (rea_ik writes nan where no marker sees a
/// coordinate, e.g. the arms of a lower-body marker set) in `q` (frames × the model's coordinates):
/// the loop needs a whole-body motion, so a coordinate with no value at all is held at 0 (the
/// model's reference pose) and gaps are bridged linearly (held at the ends), each with a warning.
void fillUnobservedCoordinates(const model::Model& model, Eigen::MatrixXd& q, std::vector<std::string>& warnings);

}  // namespace rea::prep
