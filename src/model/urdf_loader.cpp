// URDF loading with urdfdom. urdfdom reports problems through console_bridge and returns null,
// so its messages are captured and put into the ModelError; tinyxml (which urdfdom itself uses)
// gives the line numbers and the file order of joints, so the coordinate order is the file's.
#include "rea/model/urdf_loader.hpp"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace rea::model {
namespace {

class CapturedLog : public console_bridge::OutputHandler {
 public:
  std::vector<std::string> messages;
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages.push_back(text);
  }
};

/// Restores console_bridge's previous handler however the parse ends.
struct LogCapture {
  CapturedLog log;
  LogCapture() { console_bridge::useOutputHandler(&log); }
  ~LogCapture() { console_bridge::restorePreviousOutputHandler(); }
  std::string joined() const {
    std::string s;
    for (const auto& m : log.messages) s += (s.empty() ? "" : "; ") + m;
    return s;
  }
};

/// Line and order of each <link>/<joint> element, from tinyxml.
struct XmlIndex {
  std::map<std::string, int> link_line, joint_line, joint_order;
};

XmlIndex indexXml(const std::string& xml, const std::string& source) {
  TiXmlDocument doc;
  doc.Parse(xml.c_str());
  if (doc.Error())
    throw ModelError(source + (doc.ErrorRow() > 0 ? ": line " + std::to_string(doc.ErrorRow()) : "") +
                     ": not well-formed XML (" + doc.ErrorDesc() + ")");
  const TiXmlElement* robot = doc.RootElement();
  if (!robot || std::string(robot->Value()) != "robot")
    throw ModelError(source + ": expected a <robot> root element");
  XmlIndex index;
  int order = 0;
  for (const TiXmlElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const char* name = e->Attribute("name");
    if (!name) continue;
    const std::string tag = e->Value();
    if (tag == "link") index.link_line[name] = e->Row();
    if (tag == "joint") {
      index.joint_line[name] = e->Row();
      index.joint_order[name] = order++;
    }
  }
  return index;
}

Se3<double> toSe3(const urdf::Pose& pose) {
  Se3<double> X;
  X.R = Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
            .normalized()
            .toRotationMatrix();
  X.p = Vec3<double>(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

/// Roll and pitch from the last row, then the yaw that makes Rz(yaw) Ry(pitch) Rx(roll) = R.
/// Fitting yaw to what roll and pitch leave keeps R exact near pitch = ±90° (URDFs with
/// rpy="-1.5708 -1.5708 0" are common), where reading yaw off R directly amplifies rounding.
Vec3<double> matrixToRpy(const Mat3<double>& R) {
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double pitch = std::atan2(-R(2, 0), std::hypot(R(2, 1), R(2, 2)));
  const Mat3<double> M = R * rpyToMatrix(Vec3<double>(roll, pitch, 0.0)).transpose();
  return Vec3<double>(roll, pitch, std::atan2(M(1, 0), M(0, 0)));
}

AxisKind classifyAxis(const Vec3<double>& a) {
  if (a == Vec3<double>::UnitX()) return AxisKind::X;
  if (a == Vec3<double>::UnitY()) return AxisKind::Y;
  if (a == Vec3<double>::UnitZ()) return AxisKind::Z;
  return AxisKind::General;
}

class Builder {
 public:
  Builder(const urdf::ModelInterface& urdf, const XmlIndex& index, const std::string& source)
      : urdf_(urdf), index_(index), source_(source) {}

  Model build() {
    model_.name = urdf_.getName();
    model_.source = source_;
    model_.root_link = urdf_.getRoot()->name;
    visit(*urdf_.getRoot(), -1, Se3<double>());
    finishInertias();
    addCouplings();
    return model_;
  }

 private:
  std::string where(const std::string& kind, const std::string& name) const {
    const auto& lines = kind == "joint" ? index_.joint_line : index_.link_line;
    auto it = lines.find(name);
    std::string s = source_ + ": " + kind + " '" + name + "'";
    if (it != lines.end()) s += " (line " + std::to_string(it->second) + ")";
    return s;
  }

  std::vector<urdf::JointSharedPtr> childJointsInFileOrder(const urdf::Link& link) const {
    std::vector<urdf::JointSharedPtr> joints = link.child_joints;
    auto order = [&](const urdf::JointSharedPtr& j) {
      auto it = index_.joint_order.find(j->name);
      return it == index_.joint_order.end() ? 1 << 30 : it->second;
    };
    std::stable_sort(joints.begin(), joints.end(),
                     [&](const auto& a, const auto& b) { return order(a) < order(b); });
    return joints;
  }

  void visit(const urdf::Link& link, int body, const Se3<double>& pose_in_body) {
    model_.links[link.name] = LinkFrame{body, pose_in_body};
    accumulateInertial(link, body, pose_in_body);
    for (const auto& joint : childJointsInFileOrder(link)) {
      const urdf::LinkConstSharedPtr child = urdf_.getLink(joint->child_link_name);
      if (!child) throw ModelError(where("joint", joint->name) + ": child link '" +
                                   joint->child_link_name + "' does not exist");
      const Se3<double> placement =
          compose(pose_in_body, toSe3(joint->parent_to_joint_origin_transform));
      if (joint->type == urdf::Joint::FIXED) {
        visit(*child, body, placement);
      } else {
        const int index = addJoint(*joint, body, placement);
        visit(*child, index, Se3<double>());
      }
    }
  }

  int addJoint(const urdf::Joint& uj, int parent, const Se3<double>& placement) {
    Joint j;
    j.name = uj.name;
    j.child_link = uj.child_link_name;
    j.parent = parent;
    switch (uj.type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS: j.type = JointType::Revolute; break;
      case urdf::Joint::PRISMATIC: j.type = JointType::Prismatic; break;
      default:
        throw ModelError(where("joint", uj.name) +
                         ": unsupported joint type (expected revolute, continuous, prismatic or "
                         "fixed; spell a floating or planar joint as prismatic + revolute joints)");
    }
    const Vec3<double> axis(uj.axis.x, uj.axis.y, uj.axis.z);
    if (!axis.allFinite() || axis.norm() < 1e-12)
      throw ModelError(where("joint", uj.name) + ": <axis xyz> must be a finite nonzero vector");
    j.axis = axis.normalized();
    j.axis_kind = classifyAxis(j.axis);
    if (uj.limits && uj.type != urdf::Joint::CONTINUOUS) {
      j.lower = uj.limits->lower;
      j.upper = uj.limits->upper;
    }
    model_.joints.push_back(j);
    JointPlacement<double> jp;
    jp.set(placement.p, matrixToRpy(placement.R));
    model_.parameters.joints.push_back(jp);
    spatial_.emplace_back();
    return model_.nv() - 1;
  }

  void accumulateInertial(const urdf::Link& link, int body, const Se3<double>& pose_in_body) {
    if (!link.inertial) return;
    const urdf::Inertial& in = *link.inertial;
    Mat3<double> I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    if (!std::isfinite(in.mass) || in.mass < 0.0)
      throw ModelError(where("link", link.name) + ": <mass value> must be finite and >= 0, got " +
                       std::to_string(in.mass));
    if (!I.allFinite())
      throw ModelError(where("link", link.name) + ": <inertia> has non-finite entries");
    const double min_eig = Eigen::SelfAdjointEigenSolver<Mat3<double>>(I).eigenvalues()(0);
    // Relative tolerance: CAD-exported inertias are often PSD only to rounding.
    // Physically impossible, but common on tiny links of robot URDFs and accepted by other
    // tools: load it as given and say so.
    if (min_eig < -1e-6 * std::max(I.trace(), 1e-12))
      model_.warnings.push_back(where("link", link.name) +
                                ": <inertia> is not positive semi-definite (smallest eigenvalue " +
                                std::to_string(min_eig) + "); used as given");
    if (body < 0) return;  // mass fixed to the world does not move
    // Inertial frame -> body frame, then about the body origin.
    const Se3<double> X = compose(pose_in_body, toSe3(in.origin));
    SpatialInertia<double> local;
    local.m = in.mass;
    local.I = I;  // about the COM, which is the inertial frame origin
    spatial_[body] += actInertia(X, local);
  }

  void finishInertias() {
    model_.parameters.bodies.resize(model_.nv());
    for (int i = 0; i < model_.nv(); ++i) {
      const SpatialInertia<double>& s = spatial_[i];
      const Vec3<double> c = s.m > 0.0 ? Vec3<double>(s.h / s.m) : Vec3<double>::Zero();
      const Mat3<double> C = skew(c);
      model_.parameters.bodies[i].set(s.m, c, s.I + s.m * (C * C));
    }
  }

  void addCouplings() {
    for (int i = 0; i < model_.nv(); ++i) {
      const urdf::JointConstSharedPtr uj = urdf_.getJoint(model_.joints[i].name);
      if (!uj->mimic) continue;
      Coupling c;
      c.dependent = i;
      c.multiplier = uj->mimic->multiplier;
      c.offset = uj->mimic->offset;
      for (int k = 0; k < model_.nv(); ++k)
        if (model_.joints[k].name == uj->mimic->joint_name) c.independent = k;
      if (c.independent < 0 || c.independent == i) {
        // As other URDF tools do, a mimic tag that names no other movable joint is ignored.
        model_.warnings.push_back(where("joint", uj->name) + ": <mimic joint='" +
                                  uj->mimic->joint_name +
                                  "'> names no other movable joint; the joint stays independent");
        continue;
      }
      model_.couplings.push_back(c);
    }
    resolveCouplingChains();
  }

  /// A mimics B mimics C becomes A mimics C (multipliers and offsets composed).
  void resolveCouplingChains() {
    for (size_t pass = 0; pass <= model_.couplings.size(); ++pass) {
      bool changed = false;
      for (Coupling& c : model_.couplings)
        for (const Coupling& d : model_.couplings)
          if (c.independent == d.dependent) {
            c.offset += c.multiplier * d.offset;
            c.multiplier *= d.multiplier;
            c.independent = d.independent;
            changed = true;
          }
      if (!changed) return;
    }
    throw ModelError(source_ + ": <mimic> tags form a cycle");
  }

  const urdf::ModelInterface& urdf_;
  const XmlIndex& index_;
  std::string source_;
  Model model_;
  std::vector<SpatialInertia<double>> spatial_;
};

}  // namespace

Model loadUrdfString(const std::string& xml, const std::string& source) {
  const XmlIndex index = indexXml(xml, source);
  urdf::ModelInterfaceSharedPtr urdf;
  {
    LogCapture capture;
    urdf = urdf::parseURDF(xml);
    if (!urdf) {
      const std::string why = capture.joined();
      throw ModelError(source + ": invalid URDF: " + (why.empty() ? "parse failed" : why));
    }
  }
  if (!urdf->getRoot()) throw ModelError(source + ": URDF has no root link");
  return Builder(*urdf, index, source).build();
}

Model loadUrdfFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ModelError(path + ": cannot open URDF file");
  std::stringstream ss;
  ss << in.rdbuf();
  return loadUrdfString(ss.str(), path);
}

}  // namespace rea::model
