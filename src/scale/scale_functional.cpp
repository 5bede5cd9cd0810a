// Functional knee and ankle centres of a motion trial (landmarks `functional: true`), for
// trials whose markers give no epicondyle or malleolus: the hinge axis of the distal segment's
// marker cluster relative to the proximal one's, and on that axis the point where the model
// puts the joint.
//
// Axis: every point of a hinge's axis is fixed in both cluster frames, c_p = R_k c_d + t_k for
// frames k (R_k, t_k: the distal cluster in the proximal one's frame, from rigid fits), so the
// 3K x 6 system [I, -R_k] [c_p; c_d] = t_k has a line of solutions whose direction is its
// smallest right singular vector (the axis in both frames; Ehrig et al. 2007, J Biomech
// 40(10):2150-2157, "SARA"). The second-smallest singular value measures how much else the
// motion determines; their ratio says how hinge-like the motion was.
//
// Centre on the axis: the model's joint lies on its own axis at a known place relative to a
// nearby anatomical reference, and the same rule on the measured axis gives the centre:
//  * knee: at the foot of the hip centre on the knee axis (the femur frame's Z axis through the
//    knee, the hip at its origin);
//  * ankle: at the model's distance along its axis from the axis point nearest the foot's long
//    axis (the heel-to-toe line of the foot landmarks). An anchor 5-7 cm away keeps the centre
//    where it belongs when the axis direction is off, as a two-axis ankle-subtalar complex makes
//    it (anchored on the knee, 40 cm up, the measured shank came out 5 mm long and the foot
//    2-4 cm medial on the synthetic trial).
#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/SVD>

#include "rea/ik/ik.hpp"
#include "scale_detail.hpp"

namespace rea::prep::detail {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Vector3d lateralJointAxis(const model::FullBodyDescription& d, const std::string& joint, const std::string& sx) {
  const std::string coordinate = joint == "knee" ? "knee_angle" + sx : "ankle_angle" + sx;
  Vector3d axis = Vector3d::UnitZ();
  for (const model::GeneratedJoint& j : d.joints)
    if (j.name == coordinate) axis = j.axis.normalized();
  return (sx == "_r" ? 1.0 : -1.0) * axis.z() < 0.0 ? Vector3d(-axis) : axis;
}

namespace {

struct Pose {
  Matrix3d R = Matrix3d::Identity();
  Vector3d p = Vector3d::Zero();
  bool ok = false;
};

// The foot landmarks' markers (heel, toe) in the distal (foot) cluster's frame: means over the
// frames of their positions there.
std::pair<Vector3d, Vector3d> footLine(const io::MarkerTable& table, const std::vector<int>& frames,
                                       const std::vector<Pose>& foot, const std::pair<int, int>& columns) {
  Vector3d heel = Vector3d::Zero(), toe = Vector3d::Zero();
  int n = 0;
  for (size_t k = 0; k < frames.size(); ++k) {
    const int f = frames[k];
    if (!foot[k].ok || table.missing(f, columns.first) || table.missing(f, columns.second)) continue;
    heel += foot[k].R.transpose() * (table.frames[f].col(columns.first) - foot[k].p);
    toe += foot[k].R.transpose() * (table.frames[f].col(columns.second) - foot[k].p);
    ++n;
  }
  if (n == 0) throw ScaleError("functional ankle: the heel and toe markers are never seen with the foot's cluster");
  return {heel / n, toe / n};
}

// The marker set's markers on `body` that the trial has (static-only ones excluded).
std::vector<int> clusterColumns(const model::MarkerSet& set, const io::MarkerTable& table, const std::string& body,
                                std::vector<std::string>& names) {
  std::vector<int> out;
  for (const model::MarkerDef& m : set.markers) {
    const int c = table.markerIndex(m.name);
    if (m.body != body || m.static_only || c < 0) continue;
    out.push_back(c);
    names.push_back(m.name);
  }
  return out;
}

// Rigid poses of a cluster in each frame, its reference shape from the first frame that sees
// every marker (centred); frames with fewer than three of its markers get ok = false.
std::vector<Pose> clusterPoses(const io::MarkerTable& table, const std::vector<int>& frames,
                               const std::vector<int>& cols, const std::string& where, const std::string& body) {
  int ref = -1;
  for (int f : frames)
    if (std::all_of(cols.begin(), cols.end(), [&](int c) { return !table.missing(f, c); })) {
      ref = f;
      break;
    }
  if (ref < 0)
    throw config::ConfigError(where + ": no fitted frame shows every marker of " + body +
                              " (a functional joint needs them)");
  Vector3d centroid = Vector3d::Zero();
  for (int c : cols) centroid += table.frames[ref].col(c);
  centroid /= double(cols.size());
  std::vector<Pose> out;
  for (int f : frames) {
    std::vector<Vec3<double>> local, measured;
    for (int c : cols)
      if (!table.missing(f, c))
        local.push_back(table.frames[ref].col(c) - centroid), measured.push_back(table.frames[f].col(c));
    Pose pose;
    if (local.size() >= 3) {
      const RigidFit fit = fitRigidBody(local, measured);
      pose = {fit.R, fit.p, fit.ok};
    }
    out.push_back(pose);
  }
  return out;
}

// Parameter s of the point p1 + s u nearest the line p2 + t v.
double nearestOnLine(const Vector3d& p1, const Vector3d& u, const Vector3d& p2, const Vector3d& v) {
  const Vector3d w = p1 - p2;
  const double a = u.dot(u), b = u.dot(v), c = v.dot(v), d = u.dot(w), e = v.dot(w);
  const double den = a * c - b * b;
  return std::abs(den) < 1e-12 ? 0.0 : (b * e - c * d) / den;
}

// The ankle centre's signed distance along the model's (lateral) ankle axis from the axis point
// nearest the heel-to-toe-tip line, at q = 0 in the tibia frame (the talus and calcn frames are
// aligned with it there; calcn sits at the subtalar joint's origin in the talus frame).
double modelAnkleAlongAxis(const model::FullBodyDescription& d, const std::string& sx) {
  const Vector3d ankle = d.landmarks.at("ankle" + sx).position;
  Vector3d calcn = ankle;
  for (const model::GeneratedJoint& j : d.joints)
    if (j.name == "subtalar_angle" + sx) calcn += j.origin;
  const Vector3d heel = calcn + d.landmarks.at("heel" + sx).position;
  const Vector3d toe = calcn + d.landmarks.at("toe_tip" + sx).position;
  const Vector3d axis = lateralJointAxis(d, "ankle", sx);
  return -nearestOnLine(ankle, axis, heel, toe - heel);
}

struct HingeSolution {
  Vector3d point_p, axis_p, point_d, axis_d;  // a point on the axis and its direction, both frames
  double ratio = 0.0;
  double residual = 0.0;
};

HingeSolution solveHinge(const std::vector<Pose>& prox, const std::vector<Pose>& dist, const std::string& where) {
  std::vector<int> use;
  for (size_t k = 0; k < prox.size(); ++k)
    if (prox[k].ok && dist[k].ok) use.push_back(int(k));
  if (use.size() < 10)
    throw config::ConfigError(where + ": only " + std::to_string(use.size()) +
                              " fitted frames show both clusters (a functional joint needs at least 10)");
  Eigen::MatrixXd A(3 * use.size(), 6);
  Eigen::VectorXd b(3 * use.size());
  for (size_t i = 0; i < use.size(); ++i) {
    const Pose& p = prox[size_t(use[i])];
    const Pose& d = dist[size_t(use[i])];
    const Matrix3d R = p.R.transpose() * d.R;
    A.block<3, 3>(3 * long(i), 0) = Matrix3d::Identity();
    A.block<3, 3>(3 * long(i), 3) = -R;
    b.segment<3>(3 * long(i)) = p.R.transpose() * (d.p - p.p);
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd s = svd.singularValues();
  if (!(s[4] > 1e-9))
    throw ScaleError(where + ": the two segments barely move relative to each other: no functional axis");
  // Minimum-norm solution with the axis direction (the smallest singular value) left out.
  Eigen::VectorXd x = Eigen::VectorXd::Zero(6);
  for (int i = 0; i < 5; ++i) x += svd.matrixV().col(i) * (svd.matrixU().col(i).dot(b) / s[i]);
  const Eigen::VectorXd v = svd.matrixV().col(5);
  HingeSolution h;
  h.point_p = x.head<3>();
  h.point_d = x.tail<3>();
  const double n = v.head<3>().norm();
  h.axis_p = v.head<3>() / n;
  h.axis_d = v.tail<3>() / n;
  h.ratio = s[5] / s[4];
  h.residual = (A * x - b).norm() / std::sqrt(double(use.size()));
  return h;
}

Vector3d toWorld(const Pose& p, const Vector3d& local) { return p.R * local + p.p; }

void fitJoint(const io::MarkerTable& table, const std::vector<int>& frames, const model::MarkerSet& set,
              const model::FullBodyDescription& generic, const std::string& joint, const std::string& sx,
              const SideLandmarks& side, const std::string& where, std::vector<StaticLandmarks>& lms, MotionFit& fit) {
  const std::pair<int, int> feet{table.markerIndex(side.heel.marker), table.markerIndex(side.toe.marker)};
  if (feet.first < 0 || feet.second < 0)
    throw config::ConfigError((feet.first < 0 ? side.heel.where : side.toe.where) + ": the foot marker is not in " +
                              "the motion trial (a functional ankle needs the heel and toe)");
  const std::string prox_body = joint == "knee" ? "femur" + sx : "tibia" + sx;
  const std::string dist_body = joint == "knee" ? "tibia" + sx : "calcn" + sx;
  const std::string proximal_centre = joint == "knee" ? "hip" + sx : "knee" + sx;
  FunctionalJoint info;
  info.joint = joint + sx;
  const std::vector<int> pc = clusterColumns(set, table, prox_body, info.proximal);
  const std::vector<int> dc = clusterColumns(set, table, dist_body, info.distal);
  if (pc.size() < 3 || dc.size() < 3)
    throw config::ConfigError(where + ": a functional " + joint + " needs at least three markers on each of " +
                              prox_body + " and " + dist_body + " in the marker set and the trial (found " +
                              std::to_string(pc.size()) + " and " + std::to_string(dc.size()) + ")");
  if (!lms.front().points.count(proximal_centre))
    throw config::ConfigError(where + ": a functional " + joint + " needs the " + proximal_centre + " centre");
  const std::vector<Pose> prox = clusterPoses(table, frames, pc, where, prox_body);
  const std::vector<Pose> dist = clusterPoses(table, frames, dc, where, dist_body);
  HingeSolution h = solveHinge(prox, dist, where);
  // The proximal centre in the proximal cluster's frame (fixed there for a rigid segment: mean),
  // and the axis made to point laterally (pelvis Z, this side's sign).
  Vector3d centre_local = Vector3d::Zero(), lateral_local = Vector3d::Zero();
  int n = 0;
  const double sign = sx == "_r" ? 1.0 : -1.0;
  for (size_t k = 0; k < frames.size(); ++k) {
    if (!prox[k].ok) continue;
    centre_local += prox[k].R.transpose() * (lms[k].points.at(proximal_centre) - prox[k].p);
    lateral_local += sign * (prox[k].R.transpose() * lms[k].pelvis.R.col(2));
    ++n;
  }
  centre_local /= n;
  if (h.axis_p.dot(lateral_local) < 0.0) h.axis_p = -h.axis_p, h.axis_d = -h.axis_d;
  // The centre's parameter s on the axis line (point_p + s axis_p, point_d + s axis_d).
  double anchor = 0.0, along = 0.0;
  if (joint == "knee") {
    anchor = (centre_local - h.point_p).dot(h.axis_p);  // the hip centre's foot on the axis
  } else {
    const auto [heel, toe] = footLine(table, frames, dist, feet);
    anchor = nearestOnLine(h.point_d, h.axis_d, heel, toe - heel);
    along = modelAnkleAlongAxis(generic, sx);
  }
  const double s = anchor + along;
  const Vector3d c_p = h.point_p + s * h.axis_p, c_d = h.point_d + s * h.axis_d;
  for (size_t k = 0; k < frames.size(); ++k) {
    const bool both = prox[k].ok && dist[k].ok;
    const Vector3d centre = both ? Vector3d(0.5 * (toWorld(prox[k], c_p) + toWorld(dist[k], c_d)))
                                 : (prox[k].ok ? toWorld(prox[k], c_p) : toWorld(dist[k], c_d));
    const Vector3d axis = prox[k].ok ? Vector3d(prox[k].R * h.axis_p) : Vector3d(dist[k].R * h.axis_d);
    lms[k].points[joint + sx] = centre;
    lms[k].points[joint + "_axis" + sx] = centre + kAxisTargetM * axis;
  }
  info.residual_m = h.residual;
  info.hinge_ratio = h.ratio;
  info.axis_offset_m = along;  // ankle: from the axis point nearest the heel-toe line
  info.frames = int(frames.size());
  std::ostringstream note;
  note << joint << sx << ": functional hinge of " << dist_body << "'s markers relative to " << prox_body
       << "'s (SARA axis), centre where the model puts the joint on its axis";
  for (StaticLandmarks& lm : lms) lm.notes.push_back(note.str());
  fit.functional.push_back(info);
}

}  // namespace

void functionalJoints(const io::MarkerTable& table, const std::vector<int>& frames, const ScaleConfig& c,
                      const model::MarkerSet& set, std::vector<StaticLandmarks>& lms, MotionFit& fit) {
  model::SubjectSpec spec = c.subject;
  spec.measured = {};
  const model::FullBodyDescription generic = model::describeFullBody(spec);
  for (const std::string sx : {"_r", "_l"}) {
    const SideLandmarks& side = sx == "_r" ? c.landmarks.right : c.landmarks.left;
    if (side.knee.functional)
      fitJoint(table, frames, set, generic, "knee", sx, side, side.knee.functional_where, lms, fit);
    if (side.ankle.functional)
      fitJoint(table, frames, set, generic, "ankle", sx, side, side.ankle.functional_where, lms, fit);
  }
}

}  // namespace rea::prep::detail
