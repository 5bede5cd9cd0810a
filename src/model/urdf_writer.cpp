#include "rea/model/urdf_writer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include "rea/io/atomic_file.hpp"
#include "rea/model/xml_text.hpp"

namespace rea::model {
namespace {

/// The loader refuses numbers beyond this in <limit>; unbounded limits are written as it.
constexpr double kLimitBound = 1e6;
/// urdfdom requires effort and velocity; the model has no use for them.
constexpr double kEffort = 1e4, kVelocity = 100.0;

/// R = Rz(yaw) Ry(pitch) Rx(roll): roll and pitch from the last row, yaw fitted to what they
/// leave, which stays exact near pitch = ±90°.
Vec3<double> rpyOf(const Mat3<double>& R) {
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double pitch = std::atan2(-R(2, 0), std::hypot(R(2, 1), R(2, 2)));
  const Mat3<double> rest = R * rpyToMatrix(Vec3<double>(roll, pitch, 0.0)).transpose();
  return Vec3<double>(roll, pitch, std::atan2(rest(1, 0), rest(0, 0)));
}

std::string origin(const Vec3<double>& xyz, const Vec3<double>& rpy) {
  return "<origin xyz=\"" + xml::vector(xyz) + "\" rpy=\"" + xml::vector(rpy) + "\"/>";
}

double bounded(double x) { return std::clamp(x, -kLimitBound, kLimitBound); }

bool unbounded(double x) { return std::abs(x) >= 1e299; }

const std::string& bodyLink(const Model& model, int body) {
  return body < 0 ? model.root_link : model.joints[body].child_link;
}

/// The loader numbers coordinates in depth-first pre-order over the file's joint order; a
/// model in another topological order would come back with its coordinates permuted.
void checkPreOrder(const Model& model) {
  std::vector<int> path;  // bodies from the root to the last joint's body
  for (int i = 0; i < model.nv(); ++i) {
    const int parent = model.joints[i].parent;
    while (!path.empty() && path.back() != parent) path.pop_back();
    if (parent >= 0 && path.empty())
      throw ModelError(model.source + ": toUrdf: joint '" + model.joints[i].name +
                       "' is not in depth-first order (a URDF would reorder the coordinates)");
    path.push_back(i);
  }
}

void checkParameters(const Model& model, const Parameters<double>& params) {
  if (int(params.joints.size()) != model.nv() || int(params.bodies.size()) != model.nv())
    throw ModelError(model.source + ": toUrdf: parameters for " + std::to_string(params.joints.size()) +
                     " joints and " + std::to_string(params.bodies.size()) + " bodies, the model has " +
                     std::to_string(model.nv()));
  std::vector<double> x(size_t(params.size()));
  params.toVector(x.data());
  for (size_t k = 0; k < x.size(); ++k)
    if (!std::isfinite(x[k]))
      throw ModelError(model.source + ": toUrdf: parameter " + std::to_string(k) + " is not finite");
}

void writeLink(std::ostream& out, const std::string& name, const BodyInertia<double>* body) {
  const bool massive = body && (body->mass != 0.0 || !body->inertia.isZero(0.0));
  if (!massive) {
    out << "  <link name=\"" << xml::escaped(name) << "\"/>\n";
    return;
  }
  const Mat3<double>& I = body->inertia;
  out << "  <link name=\"" << xml::escaped(name) << "\">\n"
      << "    <inertial>\n"
      << "      " << origin(body->com, Vec3<double>::Zero()) << "\n"
      << "      <mass value=\"" << xml::number(body->mass) << "\"/>\n"
      << "      <inertia ixx=\"" << xml::number(I(0, 0)) << "\" ixy=\"" << xml::number(I(0, 1)) << "\" ixz=\""
      << xml::number(I(0, 2)) << "\" iyy=\"" << xml::number(I(1, 1)) << "\" iyz=\"" << xml::number(I(1, 2))
      << "\" izz=\"" << xml::number(I(2, 2)) << "\"/>\n"
      << "    </inertial>\n"
      << "  </link>\n";
}

void writeMovableJoint(std::ostream& out, const Model& model, const Parameters<double>& params, int i) {
  const Joint& j = model.joints[i];
  const bool limited = !(unbounded(j.lower) && unbounded(j.upper));
  const char* type = j.type == JointType::Prismatic ? "prismatic" : limited ? "revolute" : "continuous";
  out << "  <joint name=\"" << xml::escaped(j.name) << "\" type=\"" << type << "\">\n"
      << "    <parent link=\"" << xml::escaped(bodyLink(model, j.parent)) << "\"/>\n"
      << "    <child link=\"" << xml::escaped(j.child_link) << "\"/>\n"
      << "    " << origin(params.joints[i].xyz, params.joints[i].rpy) << "\n"
      << "    <axis xyz=\"" << xml::vector(j.axis) << "\"/>\n";
  if (std::string(type) != "continuous")
    out << "    <limit lower=\"" << xml::number(bounded(j.lower)) << "\" upper=\"" << xml::number(bounded(j.upper))
        << "\" effort=\"" << xml::number(kEffort) << "\" velocity=\"" << xml::number(kVelocity) << "\"/>\n";
  for (const Coupling& c : model.couplings)
    if (c.dependent == i)
      out << "    <mimic joint=\"" << xml::escaped(model.joints[c.independent].name) << "\" multiplier=\""
          << xml::number(c.multiplier) << "\" offset=\"" << xml::number(c.offset) << "\"/>\n";
  out << "  </joint>\n";
}

/// Links merged into a body (or welded to the world), each as a massless link on a fixed joint.
void writeMergedLinks(std::ostream& out, const Model& model) {
  std::set<std::string> body_links{model.root_link}, joint_names;
  for (const Joint& j : model.joints) {
    body_links.insert(j.child_link);
    joint_names.insert(j.name);
  }
  for (const auto& [name, frame] : model.links) {
    if (body_links.count(name)) continue;
    std::string joint = name + "_fixed";
    while (!joint_names.insert(joint).second) joint += "_";
    writeLink(out, name, nullptr);
    out << "  <joint name=\"" << xml::escaped(joint) << "\" type=\"fixed\">\n"
        << "    <parent link=\"" << xml::escaped(bodyLink(model, frame.body)) << "\"/>\n"
        << "    <child link=\"" << xml::escaped(name) << "\"/>\n"
        << "    " << origin(frame.pose_in_body.p, rpyOf(frame.pose_in_body.R)) << "\n"
        << "  </joint>\n";
  }
}

}  // namespace

std::string toUrdf(const Model& model, const Parameters<double>& params, const std::string& comment) {
  checkParameters(model, params);
  checkPreOrder(model);
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n";
  if (!comment.empty()) out << "<!-- " << xml::comment(comment) << " -->\n";
  out << "<robot name=\"" << xml::escaped(model.name) << "\">\n";
  writeLink(out, model.root_link, nullptr);  // mass welded to the world takes no part
  for (int i = 0; i < model.nv(); ++i) {
    writeMovableJoint(out, model, params, i);
    writeLink(out, model.joints[i].child_link, &params.bodies[i]);
  }
  writeMergedLinks(out, model);
  out << "</robot>\n";
  return out.str();
}

void saveUrdf(const Model& model, const Parameters<double>& params, const std::string& path,
              const std::string& comment) {
  const std::string text = toUrdf(model, params, comment);
  io::AtomicFile file(path);
  if (std::fwrite(text.data(), 1, text.size(), file.stream()) != text.size())
    throw io::InputError(path + ": write failed");
  file.commit();
}

}  // namespace rea::model
