// Landmarks of a static trial: lab frame, pelvis anatomical frame, hip regressions, joint
// centres and segment lengths. Pure geometry on the averaged frame.
#include <cmath>
#include <sstream>

#include "scale_detail.hpp"

namespace rea::prep {

namespace {

Eigen::Vector3d axisOf(const std::string& text) {
  const bool negative = !text.empty() && text[0] == '-';
  const std::string name = negative ? text.substr(1) : text;
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  if (name == "X" || name == "x")
    v.x() = 1.0;
  else if (name == "Y" || name == "y")
    v.y() = 1.0;
  else if (name == "Z" || name == "z")
    v.z() = 1.0;
  else
    throw ScaleError("lab axis '" + text + "' is not one of X, Y, Z, -X, -Y, -Z");
  return negative ? -v : v;
}

std::string fmt(const Eigen::Vector3d& p) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(4);
  out << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return out.str();
}

}  // namespace

Eigen::Matrix3d LabFrame::worldFromLab() const {
  const Eigen::Vector3d f = axisOf(forward), u = axisOf(up);
  if (std::abs(f.dot(u)) > 0.5)
    throw ScaleError("lab_frame: up '" + up + "' and forward '" + forward + "' are parallel");
  Eigen::Matrix3d R;  // rows: world X (forward), Y (up), Z (right) in lab coordinates
  R.row(0) = f.transpose();
  R.row(1) = u.transpose();
  R.row(2) = f.cross(u).transpose();
  return R;
}

PelvisFrame pelvisAnatomicalFrame(const Eigen::Vector3d& right_asis, const Eigen::Vector3d& left_asis,
                                  const Eigen::Vector3d& sacrum) {
  PelvisFrame p;
  p.origin = 0.5 * (right_asis + left_asis);
  const Eigen::Vector3d across = right_asis - left_asis;
  const Eigen::Vector3d forward = p.origin - sacrum;
  p.width = across.norm();
  p.depth = forward.norm();
  if (p.width < 1e-3 || p.depth < 1e-3) throw ScaleError("pelvis markers coincide: cannot build the pelvis frame");
  const Eigen::Vector3d z = across / p.width;
  Eigen::Vector3d x = forward - forward.dot(z) * z;
  if (x.norm() < 1e-3) throw ScaleError("sacrum lies on the ASIS line: cannot build the pelvis frame");
  x.normalize();
  p.R.col(0) = x;
  p.R.col(1) = z.cross(x);
  p.R.col(2) = z;
  return p;
}

// Harrington et al. 2007, J Biomech 40(3):595-602: regression on pelvis width and depth,
// coefficients in mm, pelvis frame with origin at the ASIS midpoint, X anterior, Y superior,
// Z right.
Eigen::Vector3d hipCentreHarrington2007(double pelvis_width_m, double pelvis_depth_m, bool right) {
  const double pw = pelvis_width_m * 1000.0, pd = pelvis_depth_m * 1000.0;
  const Eigen::Vector3d mm(-0.24 * pd - 9.9, -0.30 * pw - 10.9, (right ? 1.0 : -1.0) * (0.33 * pw + 7.3));
  return mm / 1000.0;
}

// Bell, Pedersen & Brand 1990, J Biomech 23(6):617-621: fractions of the pelvis width, same frame.
Eigen::Vector3d hipCentreBell1990(double pelvis_width_m, bool right) {
  return pelvis_width_m * Eigen::Vector3d(-0.19, -0.30, (right ? 1.0 : -1.0) * 0.36);
}

namespace detail {

AveragedFrame averageFrames(const io::MarkerTable& table, double start_s, double end_s, const std::string& where,
                            const std::string& trial) {
  AveragedFrame out;
  out.mean = Eigen::Matrix3Xd::Zero(3, table.numMarkers());
  Eigen::VectorXi count = Eigen::VectorXi::Zero(table.numMarkers());
  for (int f = 0; f < table.numFrames(); ++f) {
    if (table.times[f] < start_s - 1e-9 || table.times[f] > end_s + 1e-9) continue;
    out.frames.push_back(f);
    for (int m = 0; m < table.numMarkers(); ++m) {
      if (table.missing(f, m)) continue;
      out.mean.col(m) += table.frames[f].col(m);
      ++count[m];
    }
  }
  if (out.frames.empty()) {
    std::ostringstream msg;
    msg << where << ": no frame of " << trial << " lies in the configured time range " << start_s << " - " << end_s
        << " s; the trial holds " << table.numFrames() << " frames at " << (table.numFrames() ? table.times[0] : 0.0)
        << " - " << (table.numFrames() ? table.times[table.numFrames() - 1] : 0.0) << " s";
    throw config::ConfigError(msg.str());
  }
  for (int m = 0; m < table.numMarkers(); ++m)
    out.mean.col(m) =
        count[m] > 0 ? Eigen::Vector3d(out.mean.col(m) / count[m]) : Eigen::Vector3d::Constant(std::nan(""));
  return out;
}

std::vector<double> staticMotion(const io::MarkerTable& table, const AveragedFrame& avg) {
  std::vector<double> out(table.numMarkers(), std::nan(""));
  for (int m = 0; m < table.numMarkers(); ++m) {
    double sum = 0.0;
    int n = 0;
    for (int f : avg.frames) {
      if (table.missing(f, m)) continue;
      sum += (table.frames[f].col(m) - avg.mean.col(m)).squaredNorm();
      ++n;
    }
    if (n > 0) out[m] = std::sqrt(sum / n);
  }
  return out;
}

Eigen::Vector3d LandmarkInput::point(const MarkerField& field) const {
  const int i = table.markerIndex(field.marker);
  if (i < 0)
    throw config::ConfigError(field.where + ": marker '" + field.marker + "' is not in the static trial " + trial);
  const Eigen::Vector3d p = mean.col(i);
  if (!p.allFinite())
    throw config::ConfigError(field.where + ": marker '" + field.marker + "' is missing in every averaged frame of " +
                              trial);
  return p;
}

namespace {

// A joint centre given as a marker; the lateral/medial pair or width_m, if given, set the width.
void centreMarker(const LandmarkInput& in, const JointMarkers& j, const std::string& key, StaticLandmarks& out) {
  out.points[key] = in.point(j.centre);
  std::string note = key + ": marker " + j.centre.marker + " (a joint-centre marker)";
  if (j.lateral.given() && j.medial.given()) {
    out.widths[key] = (in.point(j.lateral) - in.point(j.medial)).norm();
    note += "; width from " + j.lateral.marker + " and " + j.medial.marker;
  } else if (j.width_m) {
    out.widths[key] = *j.width_m;
    note += "; width as configured";
  }
  out.notes.push_back(note);
}

// The joint centre `half_width` medial of its lateral marker. The medial direction is the pelvis
// lateral axis made perpendicular to the segment ending at the joint (proximal joint -> this
// centre), found by fixed-point iteration: the epicondylar and malleolar axes are perpendicular
// to their segment, so an abducted leg (a wide stance) keeps its centre on the segment instead
// of half a width times the abduction angle along it. Legs parallel to the pelvis's vertical
// give the pelvis axis itself.
Eigen::Vector3d medialOf(const Eigen::Vector3d& lateral_marker, double half_width, const Eigen::Vector3d& lateral_dir,
                         const Eigen::Vector3d* proximal) {
  Eigen::Vector3d centre = lateral_marker - half_width * lateral_dir;
  if (!proximal) return centre;
  for (int k = 0; k < 5; ++k) {
    const Eigen::Vector3d axis = *proximal - centre;
    if (axis.norm() < 1e-3) break;
    const Eigen::Vector3d u = axis.normalized();
    const Eigen::Vector3d dir = lateral_dir - lateral_dir.dot(u) * u;
    if (dir.norm() < 0.5) break;  // segment within 30 deg of the pelvis axis: no medial direction left
    centre = lateral_marker - half_width * dir.normalized();
  }
  return centre;
}

// Centre and width of a joint from its lateral marker and the medial marker or the width;
// `lateral_dir` points from the body's midline out through this side, `proximal` is the joint
// centre at the other end of the segment (nullptr: none).
void jointCentre(const LandmarkInput& in, const JointMarkers& j, const std::string& joint, const std::string& sx,
                 const Eigen::Vector3d& lateral_dir, StaticLandmarks& out, const Eigen::Vector3d* proximal = nullptr) {
  const std::string key = joint + sx;
  if (j.functional) return;  // from the motion (scale_functional.cpp), after the landmarks
  if (j.centre.given()) return centreMarker(in, j, key, out);
  const Eigen::Vector3d lat = in.point(j.lateral);
  if (j.medial.given()) {
    const Eigen::Vector3d med = in.point(j.medial);
    out.points[joint + "_lateral" + sx] = lat;
    out.points[joint + "_medial" + sx] = med;
    out.points[key] = 0.5 * (lat + med);
    out.widths[key] = (lat - med).norm();
    out.notes.push_back(key + ": midpoint of " + j.lateral.marker + " and " + j.medial.marker);
    return;
  }
  const double w = *j.width_m;  // the config requires medial or width_m
  out.points[key] = medialOf(lat, 0.5 * w, lateral_dir, proximal);
  out.widths[key] = w;
  std::ostringstream note;
  note << key << ": " << j.lateral.marker << " moved medially by half the configured width " << w
       << " m (pelvis Z made perpendicular to the segment" << (proximal ? "" : "; no proximal joint: pelvis Z") << ")";
  out.notes.push_back(note.str());
}

void hipCentres(const LandmarkInput& in, const ScaleLandmarks& lm, StaticLandmarks& out) {
  const PelvisFrame& p = out.pelvis;
  bool regression = false;
  for (const bool right : {true, false}) {
    const MarkerField& marker = (right ? lm.right : lm.left).hip_centre;
    const std::string key = right ? "hip_r" : "hip_l";
    if (marker.given()) {
      out.points[key] = in.point(marker);
      out.notes.push_back(key + ": marker " + marker.marker + " (a joint-centre marker)");
      continue;
    }
    regression = true;
    const Eigen::Vector3d local = lm.hip_regression == HipRegression::Harrington2007
                                      ? hipCentreHarrington2007(p.width, p.depth, right)
                                      : hipCentreBell1990(p.width, right);
    out.points[key] = p.toParent(local);
  }
  if (!regression) return;
  out.notes.push_back(std::string("hip centres without a marker: ") +
                      (lm.hip_regression == HipRegression::Harrington2007
                           ? "Harrington et al. 2007 (pelvis width and depth)"
                           : "Bell et al. 1990 (pelvis width)") +
                      " in the pelvis frame from " + lm.right_asis.marker + ", " + lm.left_asis.marker + ", " +
                      (lm.sacrum.given() ? lm.sacrum.marker : lm.right_psis.marker + " + " + lm.left_psis.marker));
}

// Elbow without a medial marker: the lateral marker moved by half the elbow width towards the
// shoulder-wrist centre line, perpendicular to it; without a width, the marker's foot on that
// line (a straight arm in the static pose: holds for arms down and for a T-pose alike).
void elbowCentre(const LandmarkInput& in, const JointMarkers& j, const std::string& sx, StaticLandmarks& out) {
  if (j.medial.given() || j.centre.given()) return jointCentre(in, j, "elbow", sx, Eigen::Vector3d::Zero(), out);
  if (!out.points.count("shoulder" + sx) || !out.points.count("wrist" + sx))
    throw config::ConfigError(j.lateral.where + ": an elbow without a medial marker needs shoulder" + sx +
                              " and wrist" + sx + " landmarks");
  const Eigen::Vector3d lat = in.point(j.lateral);
  const Eigen::Vector3d s = out.points.at("shoulder" + sx), w = out.points.at("wrist" + sx);
  const Eigen::Vector3d u = (w - s).normalized();
  const Eigen::Vector3d foot = s + (lat - s).dot(u) * u;
  const double to_line = (foot - lat).norm();
  const double half = j.width_m ? std::min(0.5 * *j.width_m, to_line) : to_line;
  out.points["elbow" + sx] = to_line > 0.0 ? Eigen::Vector3d(lat + half / to_line * (foot - lat)) : lat;
  out.widths["elbow" + sx] = 2.0 * half;
  out.notes.push_back("elbow" + sx + ": " + j.lateral.marker +
                      (j.width_m ? " moved by half the configured width" : " projected") + " towards the shoulder" +
                      sx + "-wrist" + sx + " line");
}

void sideLandmarks(const LandmarkInput& in, const SideLandmarks& s, bool right, StaticLandmarks& out) {
  const std::string sx = right ? "_r" : "_l";
  const double sign = right ? 1.0 : -1.0;
  const Eigen::Vector3d lateral = sign * out.pelvis.R.col(2);
  const Eigen::Vector3d hip = out.points.at("hip" + sx);
  jointCentre(in, s.knee, "knee", sx, lateral, out, &hip);
  const auto knee = out.points.find("knee" + sx);  // absent while a functional knee is still to come
  jointCentre(in, s.ankle, "ankle", sx, lateral, out, knee != out.points.end() ? &knee->second : nullptr);
  out.points["heel" + sx] = in.point(s.heel);
  out.points["toe" + sx] = in.point(s.toe);
  if (s.shoulder_centre.given()) {
    out.points["shoulder" + sx] = in.point(s.shoulder_centre);
    out.notes.push_back("shoulder" + sx + ": marker " + s.shoulder_centre.marker + " (a joint-centre marker)");
  } else if (s.acromion.given()) {
    const Eigen::Vector3d off(s.shoulder_offset.x(), s.shoulder_offset.y(), sign * s.shoulder_offset.z());
    out.points["shoulder" + sx] = in.point(s.acromion) + out.pelvis.R * off;
    out.notes.push_back("shoulder" + sx + ": " + s.acromion.marker + " + " + fmt(s.shoulder_offset) +
                        " m (anterior, superior, lateral; pelvis axes)");
  }
  if (s.wrist.lateral.given() || s.wrist.centre.given()) jointCentre(in, s.wrist, "wrist", sx, lateral, out);
  if (s.elbow.lateral.given() || s.elbow.centre.given()) elbowCentre(in, s.elbow, sx, out);
}

}  // namespace

StaticLandmarks computeLandmarks(const LandmarkInput& in, const ScaleLandmarks& lm) {
  StaticLandmarks out;
  const Eigen::Vector3d sacrum = lm.sacrum.given()
                                     ? in.point(lm.sacrum)
                                     : Eigen::Vector3d(0.5 * (in.point(lm.right_psis) + in.point(lm.left_psis)));
  out.pelvis = pelvisAnatomicalFrame(in.point(lm.right_asis), in.point(lm.left_asis), sacrum);
  out.points["asis_mid"] = out.pelvis.origin;
  hipCentres(in, lm, out);
  sideLandmarks(in, lm.right, true, out);
  sideLandmarks(in, lm.left, false, out);
  if (lm.head_top.given()) out.points["head_top"] = in.point(lm.head_top);
  return out;
}

std::map<std::string, double> segmentLengths(const StaticLandmarks& l) {
  std::map<std::string, double> out;
  auto dist = [&](const std::string& key, const std::string& a, const std::string& b) {
    if (l.points.count(a) && l.points.count(b)) out[key] = (l.points.at(a) - l.points.at(b)).norm();
  };
  for (const std::string sx : {"_r", "_l"}) {
    dist("thigh" + sx, "hip" + sx, "knee" + sx);
    dist("shank" + sx, "knee" + sx, "ankle" + sx);
    dist("foot" + sx, "heel" + sx, "toe" + sx);
    dist("upper_arm" + sx, "shoulder" + sx, "elbow" + sx);
    dist("forearm" + sx, "elbow" + sx, "wrist" + sx);
    for (const std::string joint : {"knee", "ankle", "elbow", "wrist"})
      if (l.widths.count(joint + sx)) out[joint + "_width" + sx] = l.widths.at(joint + sx);
  }
  out["pelvis_width"] = l.pelvis.width;
  out["pelvis_depth"] = l.pelvis.depth;
  dist("hip_separation", "hip_r", "hip_l");
  if (l.points.count("shoulder_r") && l.points.count("shoulder_l")) {
    const Eigen::Vector3d mids = 0.5 * (l.points.at("shoulder_r") + l.points.at("shoulder_l"));
    const Eigen::Vector3d midh = 0.5 * (l.points.at("hip_r") + l.points.at("hip_l"));
    out["trunk_height"] = (mids - midh).norm();
  }
  return out;
}

}  // namespace detail

}  // namespace rea::prep
