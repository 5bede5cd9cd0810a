// URDF loading with urdfdom. urdfdom reports problems through console_bridge and returns null,
// so its messages are captured and put into the ModelError. Before urdfdom (and the tinyxml it
// parses with) sees the text, it is checked against the size and nesting limits and read by
// tinyxml2, which gives line numbers, the file order of joints (the coordinate order is the
// file's) and the numbers urdfdom would accept silently (NaN masses, reversed limits).
#include "rea/model/urdf_loader.hpp"

#include <console_bridge/console.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <sstream>

#include "rea/io/xml_limits.hpp"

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

/// Line and order of each <link>/<joint> element, from tinyxml2.
struct XmlIndex {
  std::map<std::string, int> link_line, joint_line, joint_order;
};

/// Checks the numbers urdfdom would read without complaint but turn into NaN matrices, a
/// dropped inertial or reversed limits. Every message names the element and its line.
class NumberCheck {
 public:
  explicit NumberCheck(const std::string& source) : source_(source) {}

  void link(const tinyxml2::XMLElement& link, const std::string& name) const {
    const tinyxml2::XMLElement* in = link.FirstChildElement("inertial");
    if (!in) return;
    const std::string who = "link '" + name + "'";
    origin(*in, who);
    if (const auto* m = in->FirstChildElement("mass"))
      required(*m, who, "value"), values(*m, who, "value", 1, 0.0, kMaxMassKg, "kg");
    if (const auto* i = in->FirstChildElement("inertia"))
      for (const char* a : {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"})
        required(*i, who, a), values(*i, who, a, 1, -kMaxInertia, kMaxInertia, "kg m^2");
  }

  void joint(const tinyxml2::XMLElement& joint, const std::string& name) const {
    const std::string who = "joint '" + name + "'";
    origin(joint, who);
    if (const auto* a = joint.FirstChildElement("axis")) values(*a, who, "xyz", 3, -1e6, 1e6, "");
    if (const auto* m = joint.FirstChildElement("mimic")) {
      values(*m, who, "multiplier", 1, -1e6, 1e6, "");
      values(*m, who, "offset", 1, -1e6, 1e6, "");
    }
    const auto* l = joint.FirstChildElement("limit");
    const char* type = joint.Attribute("type");
    if (!l || !type || std::string(type) == "continuous") return;
    // Any finite bound: robot URDFs write +-1e16 for "unbounded".
    const double big = std::numeric_limits<double>::max();
    const double lower = values(*l, who, "lower", 1, -big, big, "").value_or(0.0);
    const double upper = values(*l, who, "upper", 1, -big, big, "").value_or(0.0);
    if (lower > upper)
      throw ModelError(at(*l, who) + ": <limit> lower " + std::to_string(lower) + " is above upper " +
                       std::to_string(upper) + " (expected lower <= upper)");
  }

 private:
  static constexpr double kMaxMassKg = 1e6, kMaxInertia = 1e9, kMaxOffsetM = 1e4, kMaxAngleRad = 1e3;

  std::string at(const tinyxml2::XMLElement& e, const std::string& who) const {
    return source_ + ": " + who + ", <" + e.Name() + "> (line " + std::to_string(e.GetLineNum()) + ")";
  }

  /// urdfdom needs these; checked here so the error names the line (and urdfdom's own failure
  /// path, which leaks the links it made, is not taken).
  void required(const tinyxml2::XMLElement& e, const std::string& who, const char* name) const {
    if (!e.Attribute(name)) throw ModelError(at(e, who) + ": missing attribute " + name + " (expected a number)");
  }

  void origin(const tinyxml2::XMLElement& parent, const std::string& who) const {
    const auto* o = parent.FirstChildElement("origin");
    if (!o) return;
    values(*o, who, "xyz", 3, -kMaxOffsetM, kMaxOffsetM, "m");
    values(*o, who, "rpy", 3, -kMaxAngleRad, kMaxAngleRad, "rad");
  }

  /// Parses attribute `name` (if present) as `count` numbers within [lo, hi]; returns the first.
  std::optional<double> values(const tinyxml2::XMLElement& e, const std::string& who, const char* name, int count,
                               double lo, double hi, const char* unit) const {
    const char* text = e.Attribute(name);
    if (!text) return std::nullopt;
    std::istringstream in(text);
    in.imbue(std::locale::classic());
    std::vector<double> v;
    std::string word;
    while (in >> word) {
      std::istringstream w(word);
      w.imbue(std::locale::classic());
      double x = 0;
      if (!(w >> x) || !(w >> std::ws).eof() || !std::isfinite(x) || x < lo || x > hi) {
        v.clear();
        break;
      }
      v.push_back(x);
    }
    if (int(v.size()) != count) {
      std::ostringstream range;
      range << lo << " to " << hi;
      throw ModelError(at(e, who) + ": " + name + "=\"" + std::string(text).substr(0, 60) + "\": expected " +
                       (count == 1 ? "a finite number" : "3 finite numbers") + " from " + range.str() +
                       (*unit ? std::string(" ") + unit : ""));
    }
    return v[0];
  }

  const std::string& source_;
};

XmlIndex indexXml(const std::string& xml, const std::string& source) {
  if (const std::string why = io::xmlLimitViolation(xml, kUrdfXmlLimits()); !why.empty())
    throw ModelError(source + ": " + why);
  tinyxml2::XMLDocument doc;
  doc.Parse(xml.c_str(), xml.size());
  if (doc.Error())
    throw ModelError(source + (doc.ErrorLineNum() > 0 ? ": line " + std::to_string(doc.ErrorLineNum()) : "") +
                     ": not well-formed XML (" + doc.ErrorName() + ")");
  const tinyxml2::XMLElement* robot = doc.RootElement();
  if (!robot || std::string(robot->Name()) != "robot") throw ModelError(source + ": expected a <robot> root element");
  XmlIndex index;
  const NumberCheck check(source);
  int order = 0, links = 0;
  for (const auto* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string tag = e->Name();
    links += tag == "link";
    if (links > kUrdfMaxLinks || order >= kUrdfMaxJoints)
      throw ModelError(source + ": line " + std::to_string(e->GetLineNum()) + ": more than " +
                       std::to_string(tag == "link" ? kUrdfMaxLinks : kUrdfMaxJoints) + " " + tag +
                       "s (the loader's limit)");
    const char* name = e->Attribute("name");
    if (!name) continue;
    if (tag == "link") {
      index.link_line[name] = e->GetLineNum();
      check.link(*e, name);
    }
    if (tag == "joint") {
      index.joint_line[name] = e->GetLineNum();
      index.joint_order[name] = order++;
      check.joint(*e, name);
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
    checkParents();
    traverse();
    finishInertias();
    addCouplings();
    return model_;
  }

 private:
  std::string where(const std::string& kind, const std::string& name) const {
    return source_ + ": " + named(kind, name);
  }
  std::string named(const std::string& kind, const std::string& name) const {
    const auto& lines = kind == "joint" ? index_.joint_line : index_.link_line;
    auto it = lines.find(name);
    std::string s = kind + " '" + name + "'";
    if (it != lines.end()) s += " (line " + std::to_string(it->second) + ")";
    return s;
  }

  /// A tree gives every link but the root exactly one parent joint; urdfdom keeps the last of
  /// several and accepts self-loops, which would make the traversal below run forever.
  void checkParents() const {
    std::map<std::string, std::string> parent_joint;
    std::vector<std::pair<int, urdf::JointSharedPtr>> joints;
    for (const auto& [name, joint] : urdf_.joints_) {
      auto it = index_.joint_order.find(name);
      joints.emplace_back(it == index_.joint_order.end() ? 1 << 30 : it->second, joint);
    }
    std::sort(joints.begin(), joints.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [order, joint] : joints) {
      if (joint->child_link_name == joint->parent_link_name)
        throw ModelError(where("joint", joint->name) + ": parent and child are the same link '" +
                         joint->child_link_name + "' (expected a tree)");
      const auto [it, fresh] = parent_joint.emplace(joint->child_link_name, joint->name);
      if (!fresh)
        throw ModelError(where("link", joint->child_link_name) + " has two parent joints, " +
                         named("joint", it->second) + " and " + named("joint", joint->name) +
                         " (expected a tree: one parent per link)");
    }
  }

  std::vector<urdf::JointSharedPtr> childJointsInFileOrder(const urdf::Link& link) const {
    std::vector<urdf::JointSharedPtr> joints = link.child_joints;
    auto order = [&](const urdf::JointSharedPtr& j) {
      auto it = index_.joint_order.find(j->name);
      return it == index_.joint_order.end() ? 1 << 30 : it->second;
    };
    std::stable_sort(joints.begin(), joints.end(), [&](const auto& a, const auto& b) { return order(a) < order(b); });
    return joints;
  }

  /// A link still to visit: reached through `joint` (null for the root) from `body`, at
  /// `pose_in_body` of the joint frame in that body.
  struct Pending {
    urdf::JointConstSharedPtr joint;
    urdf::LinkConstSharedPtr link;
    int body;
    Se3<double> pose_in_body;
  };

  /// Depth first in file order with an explicit stack (a 10,000-link chain must not recurse),
  /// so coordinates come out as a recursive pre-order would give them.
  void traverse() {
    std::vector<Pending> stack{{nullptr, urdf_.getRoot(), -1, Se3<double>()}};
    while (!stack.empty()) {
      Pending p = std::move(stack.back());
      stack.pop_back();
      int body = p.body;
      Se3<double> pose = p.pose_in_body;
      if (p.joint && p.joint->type != urdf::Joint::FIXED) {
        body = addJoint(*p.joint, p.body, pose);
        pose = Se3<double>();
      }
      if (!model_.links.emplace(p.link->name, LinkFrame{body, pose}).second)
        throw ModelError(where("link", p.link->name) + " is reached twice (joints form a cycle)");
      accumulateInertial(*p.link, body, pose);
      const std::vector<urdf::JointSharedPtr> children = childJointsInFileOrder(*p.link);
      for (auto it = children.rbegin(); it != children.rend(); ++it) {
        const urdf::LinkConstSharedPtr child = urdf_.getLink((*it)->child_link_name);
        if (!child)
          throw ModelError(where("joint", (*it)->name) + ": child link '" + (*it)->child_link_name +
                           "' does not exist");
        stack.push_back({*it, child, body, compose(pose, toSe3((*it)->parent_to_joint_origin_transform))});
      }
    }
    checkAllLinksReached();
  }

  /// Links urdfdom kept but the root does not reach lie on a cycle of joints.
  void checkAllLinksReached() const {
    std::string lost;
    int count = 0;
    for (const auto& [name, link] : urdf_.links_)
      if (!model_.links.count(name) && count++ < 5) lost += (lost.empty() ? "" : ", ") + named("link", name);
    if (count)
      throw ModelError(source_ + ": " + std::to_string(count) + " link(s) not connected to the root '" +
                       model_.root_link + "' (their joints form a cycle): " + lost);
  }

  int addJoint(const urdf::Joint& uj, int parent, const Se3<double>& placement) {
    Joint j;
    j.name = uj.name;
    j.child_link = uj.child_link_name;
    j.parent = parent;
    switch (uj.type) {
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
        j.type = JointType::Revolute;
        break;
      case urdf::Joint::PRISMATIC:
        j.type = JointType::Prismatic;
        break;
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
    if (!I.allFinite()) throw ModelError(where("link", link.name) + ": <inertia> has non-finite entries");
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
    std::map<std::string, int> movable;
    for (int i = 0; i < model_.nv(); ++i) movable[model_.joints[i].name] = i;
    for (int i = 0; i < model_.nv(); ++i) {
      const urdf::JointConstSharedPtr uj = urdf_.getJoint(model_.joints[i].name);
      if (!uj->mimic) continue;
      Coupling c;
      c.dependent = i;
      c.multiplier = uj->mimic->multiplier;
      c.offset = uj->mimic->offset;
      if (auto it = movable.find(uj->mimic->joint_name); it != movable.end()) c.independent = it->second;
      if (c.independent < 0 || c.independent == i) {
        // As other URDF tools do, a mimic tag that names no other movable joint is ignored.
        model_.warnings.push_back(where("joint", uj->name) + ": <mimic joint='" + uj->mimic->joint_name +
                                  "'> names no other movable joint; the joint stays independent");
        continue;
      }
      model_.couplings.push_back(c);
    }
    resolveCouplingChains();
  }

  /// A mimics B mimics C becomes A mimics C (multipliers and offsets composed). Each chain is
  /// followed at most once per coupling, so the cost is linear in the chain lengths.
  void resolveCouplingChains() {
    std::map<int, const Coupling*> of_dependent;
    for (const Coupling& c : model_.couplings) of_dependent[c.dependent] = &c;
    std::vector<Coupling> resolved = model_.couplings;
    for (Coupling& c : resolved) {
      for (std::size_t steps = 0;; ++steps) {
        auto it = of_dependent.find(c.independent);
        if (it == of_dependent.end()) break;
        if (steps >= model_.couplings.size())
          throw ModelError(where("joint", model_.joints[c.dependent].name) + ": <mimic> tags form a cycle");
        c.offset += c.multiplier * it->second->offset;
        c.multiplier *= it->second->multiplier;
        c.independent = it->second->independent;
      }
    }
    model_.couplings = resolved;
  }

  const urdf::ModelInterface& urdf_;
  const XmlIndex& index_;
  std::string source_;
  Model model_;
  std::vector<SpatialInertia<double>> spatial_;
};

}  // namespace

namespace {

/// urdfdom's links own their children through shared pointers, so joints that form a cycle
/// keep each other alive after the model is dropped; clearing the child lists frees them.
struct BreakLinkCycles {
  urdf::ModelInterface& urdf;
  ~BreakLinkCycles() {
    for (auto& [name, link] : urdf.links_) {
      link->child_links.clear();
      link->child_joints.clear();
    }
  }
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
  const BreakLinkCycles release{*urdf};
  if (!urdf->getRoot()) throw ModelError(source + ": URDF has no root link");
  return Builder(*urdf, index, source).build();
}

Model loadUrdfFile(const std::string& path) {
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > kUrdfXmlLimits().max_bytes)
    throw ModelError(path + ": " + std::to_string(bytes) + " bytes, more than the URDF limit of " +
                     std::to_string(kUrdfXmlLimits().max_bytes) + " bytes");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(path + ": cannot open URDF file");
  std::stringstream ss;
  ss << in.rdbuf();
  return loadUrdfString(ss.str(), path);
}

}  // namespace rea::model
