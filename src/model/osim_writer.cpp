#include "rea/model/osim_writer.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

#include <Eigen/Geometry>

#include "rea/io/atomic_file.hpp"
#include "rea/model/xml_text.hpp"

namespace rea::model {
namespace {

/// OpenSim reads unbounded ranges no better than huge ones; the URDF writer's bound.
constexpr double kRangeBound = 1e6;
/// Simbody's tree builder refuses a massless body followed by another massless one (the
/// intermediate links of rea's hip and root chains). A point mass this small at the body origin
/// passes it and changes no generalized force by more than ~1e-29 N (far below rounding).
constexpr double kMasslessStandIn = 1e-30;

/// OpenSim's orientation: body-fixed X-Y-Z angles, R = Rx(a) Ry(b) Rz(c).
Vec3<double> xyzBodyFixed(const Mat3<double>& R) {
  const double b = std::atan2(R(0, 2), std::hypot(R(0, 0), R(0, 1)));
  if (std::hypot(R(0, 0), R(0, 1)) < 1e-14)  // gimbal lock: c folded into a
    return Vec3<double>(std::atan2(R(2, 1), R(1, 1)), b, 0.0);
  return Vec3<double>(std::atan2(-R(1, 2), R(2, 2)), b, std::atan2(-R(0, 1), R(0, 0)));
}

/// A rotation taking unit vector `from` onto unit vector `to` (Eigen's, a half turn when they
/// are opposite).
Mat3<double> alignRotation(const Vec3<double>& from, const Vec3<double>& to) {
  return Eigen::Quaterniond::FromTwoVectors(from, to).toRotationMatrix();
}

/// The axis OpenSim's joint turns about (PinJoint: Z) or slides along (SliderJoint: X).
Vec3<double> osimAxis(const Joint& j) {
  return j.type == JointType::Prismatic ? Vec3<double>::UnitX() : Vec3<double>::UnitZ();
}

/// Path of a URDF link's OpenSim frame: the world's root link is OpenSim's ground.
std::string framePath(const Model& model, const std::string& link) {
  return link == model.root_link ? "/ground" : "/bodyset/" + link;
}

std::string bodyLink(const Model& model, int body) {
  return body < 0 ? model.root_link : model.joints[body].child_link;
}

void checkInput(const Model& model, const Parameters<double>& params, const MarkerSet& markers) {
  const std::string where = model.source + ": toOsim: ";
  if (int(params.joints.size()) != model.nv() || int(params.bodies.size()) != model.nv())
    throw ModelError(where + "parameters for " + std::to_string(params.joints.size()) + " joints and " +
                     std::to_string(params.bodies.size()) + " bodies, the model has " + std::to_string(model.nv()));
  std::vector<double> x(size_t(params.size()));
  params.toVector(x.data());
  for (size_t k = 0; k < x.size(); ++k)
    if (!std::isfinite(x[k])) throw ModelError(where + "parameter " + std::to_string(k) + " is not finite");
  for (const MarkerDef& m : markers.markers)
    if (!model.links.count(m.body) && m.body != model.root_link)
      throw ModelError(where + (markers.source.empty() ? "" : markers.source + ": ") + "marker '" + m.name +
                       "': body '" + m.body + "' is not a link of the model");
}

/// Links that become OpenSim bodies welded to their body: every link the loader merged.
std::vector<std::string> weldedLinks(const Model& model) {
  std::set<std::string> bodies{model.root_link};
  for (const Joint& j : model.joints) bodies.insert(j.child_link);
  std::vector<std::string> out;
  for (const auto& entry : model.links)
    if (!bodies.count(entry.first)) out.push_back(entry.first);
  return out;
}

/// The characters OpenSim's component paths refuse in a name (ComponentPath's invalid
/// characters), and every control byte: such a name is refused, never written.
void checkPathName(const std::string& source, const char* what, const std::string& name) {
  static const std::string kRefused = "\\/*+ \t\n";
  for (unsigned char c : name)
    if (kRefused.find(char(c)) != std::string::npos || c < 0x20 || c == 0x7f) {
      char shown[8];
      std::snprintf(shown, sizeof shown, c < 0x20 || c == 0x7f ? "0x%02x" : "'%c'", c);
      throw ModelError(source + ": toOsim: " + what + " '" + xml::printable(name) + "' holds " + shown +
                       ", which OpenSim refuses in a component name (no '\\', '/', '*', '+', space or control byte)");
    }
  if (name.empty()) throw ModelError(source + ": toOsim: a " + std::string(what) + " without a name");
}

/// OpenSim needs body names and joint names unique, and "ground" is taken.
void checkNames(const Model& model, const std::vector<std::string>& welded) {
  std::set<std::string> bodies{"ground"}, joints;
  auto add = [&](std::set<std::string>& set, const std::string& name, const char* what) {
    checkPathName(model.source, what, name);
    if (!set.insert(name).second)
      throw ModelError(model.source + ": toOsim: two OpenSim " + what + " would be named '" + name + "'");
  };
  for (const Joint& j : model.joints) {
    add(bodies, j.child_link, "bodies");
    add(joints, j.name, "joints");
  }
  for (const std::string& link : welded) {
    add(bodies, link, "bodies");
    add(joints, link + "_weld", "joints");
  }
}

/// The display shape of a body: the solid ellipsoid of its mass and central inertia, at its
/// centre of mass along its principal axes (so the GUI shows a body sized like the segment).
void writeDisplayEllipsoid(std::ostream& out, const std::string& name, const BodyInertia<double>& b) {
  const DisplayEllipsoid e = displayEllipsoid(b);
  out << "          <components>\n"
      << "            <PhysicalOffsetFrame name=\"" << xml::escaped(name) << "_centre_of_mass\">\n"
      << "              <socket_parent>..</socket_parent>\n"
      << "              <translation>" << xml::vector(b.com) << "</translation>\n"
      << "              <orientation>" << xml::vector(xyzBodyFixed(e.axes)) << "</orientation>\n"
      << "              <attached_geometry>\n"
      << "                <Ellipsoid name=\"" << xml::escaped(name) << "_shape\">\n"
      << "                  <socket_frame>..</socket_frame>\n"
      << "                  <radii>" << xml::vector(e.radii) << "</radii>\n"
      << "                </Ellipsoid>\n"
      << "              </attached_geometry>\n"
      << "            </PhysicalOffsetFrame>\n"
      << "          </components>\n";
}

void writeBody(std::ostream& out, const std::string& name, const BodyInertia<double>* b) {
  const Mat3<double> I = b ? b->inertia : Mat3<double>::Zero();
  out << "        <Body name=\"" << xml::escaped(name) << "\">\n"
      << "          <mass>" << xml::number(b && b->mass != 0.0 ? b->mass : kMasslessStandIn) << "</mass>\n"
      << "          <mass_center>" << xml::vector(b ? b->com : Vec3<double>::Zero()) << "</mass_center>\n"
      << "          <inertia>" << xml::number(I(0, 0)) << " " << xml::number(I(1, 1)) << " " << xml::number(I(2, 2))
      << " " << xml::number(I(0, 1)) << " " << xml::number(I(0, 2)) << " " << xml::number(I(1, 2)) << "</inertia>\n";
  if (b && b->mass > 0.0) writeDisplayEllipsoid(out, name, *b);
  out << "        </Body>\n";
}

void writeOffsetFrame(std::ostream& out, const std::string& name, const std::string& parent, const Vec3<double>& p,
                      const Mat3<double>& R) {
  out << "            <PhysicalOffsetFrame name=\"" << xml::escaped(name) << "\">\n"
      << "              <socket_parent>" << xml::escaped(parent) << "</socket_parent>\n"
      << "              <translation>" << xml::vector(p) << "</translation>\n"
      << "              <orientation>" << xml::vector(xyzBodyFixed(R)) << "</orientation>\n"
      << "            </PhysicalOffsetFrame>\n";
}

/// A joint between two offset frames: parent at X_pf, child at R_cf (no translation).
void writeJoint(std::ostream& out, const char* type, const std::string& name, const std::string& parent,
                const std::string& child, const Se3<double>& X_pf, const Mat3<double>& R_cf,
                const std::string& coordinates) {
  out << "        <" << type << " name=\"" << xml::escaped(name) << "\">\n"
      << "          <socket_parent_frame>" << xml::escaped(name) << "_parent_offset</socket_parent_frame>\n"
      << "          <socket_child_frame>" << xml::escaped(name) << "_child_offset</socket_child_frame>\n"
      << coordinates << "          <frames>\n";
  writeOffsetFrame(out, name + "_parent_offset", parent, X_pf.p, X_pf.R);
  writeOffsetFrame(out, name + "_child_offset", child, Vec3<double>::Zero(), R_cf);
  out << "          </frames>\n        </" << type << ">\n";
}

std::string coordinateXml(const Joint& j) {
  const double lo = std::max(j.lower, -kRangeBound), hi = std::min(j.upper, kRangeBound);
  std::ostringstream c;
  c << "          <coordinates>\n"
    << "            <Coordinate name=\"" << xml::escaped(j.name) << "\">\n"
    << "              <default_value>0</default_value>\n"
    << "              <range>" << xml::number(lo) << " " << xml::number(hi) << "</range>\n"
    << "              <clamped>false</clamped>\n"
    << "              <locked>false</locked>\n"
    << "            </Coordinate>\n"
    << "          </coordinates>\n";
  return c.str();
}

/// URDF child = origin * Rot(axis, q) = (origin * A) * Rot(e, q) * A^T with A e = axis.
void writeMovableJoint(std::ostream& out, const Model& model, const Parameters<double>& params, int i) {
  const Joint& j = model.joints[i];
  const Mat3<double> A = alignRotation(osimAxis(j), j.axis.normalized());
  Se3<double> X_pf;
  X_pf.R = params.joints[i].X.R * A;
  X_pf.p = params.joints[i].X.p;
  const char* type = j.type == JointType::Prismatic ? "SliderJoint" : "PinJoint";
  writeJoint(out, type, j.name, framePath(model, bodyLink(model, j.parent)), framePath(model, j.child_link), X_pf, A,
             coordinateXml(j));
}

void writeBodies(std::ostream& out, const Model& model, const Parameters<double>& params,
                 const std::vector<std::string>& welded) {
  out << "    <BodySet name=\"bodyset\">\n      <objects>\n";
  for (int i = 0; i < model.nv(); ++i) writeBody(out, model.joints[i].child_link, &params.bodies[i]);
  for (const std::string& link : welded) writeBody(out, link, nullptr);
  out << "      </objects>\n    </BodySet>\n";
}

void writeJoints(std::ostream& out, const Model& model, const Parameters<double>& params,
                 const std::vector<std::string>& welded) {
  out << "    <JointSet name=\"jointset\">\n      <objects>\n";
  for (int i = 0; i < model.nv(); ++i) writeMovableJoint(out, model, params, i);
  for (const std::string& link : welded) {
    const LinkFrame& f = model.links.at(link);
    writeJoint(out, "WeldJoint", link + "_weld", framePath(model, bodyLink(model, f.body)), framePath(model, link),
               f.pose_in_body, Mat3<double>::Identity(), "");
  }
  out << "      </objects>\n    </JointSet>\n";
}

void writeConstraints(std::ostream& out, const Model& model) {
  out << "    <ConstraintSet name=\"constraintset\">\n      <objects>\n";
  for (const Coupling& c : model.couplings) {
    const std::string& dep = model.joints[c.dependent].name;
    out << "        <CoordinateCouplerConstraint name=\"" << xml::escaped(dep) << "_coupler\">\n"
        << "          <coupled_coordinates_function>\n"
        << "            <LinearFunction><coefficients>" << xml::number(c.multiplier) << " " << xml::number(c.offset)
        << "</coefficients></LinearFunction>\n"
        << "          </coupled_coordinates_function>\n"
        << "          <independent_coordinate_names>" << xml::escaped(model.joints[c.independent].name)
        << "</independent_coordinate_names>\n"
        << "          <dependent_coordinate_name>" << xml::escaped(dep) << "</dependent_coordinate_name>\n"
        << "        </CoordinateCouplerConstraint>\n";
  }
  out << "      </objects>\n    </ConstraintSet>\n";
}

void writeMarkers(std::ostream& out, const Model& model, const MarkerSet& markers) {
  out << "    <MarkerSet name=\"markerset\">\n      <objects>\n";
  for (const MarkerDef& m : markers.markers)
    out << "        <Marker name=\"" << xml::escaped(m.name) << "\">\n"
        << "          <socket_parent_frame>" << xml::escaped(framePath(model, m.body)) << "</socket_parent_frame>\n"
        << "          <location>" << xml::vector(m.offset) << "</location>\n"
        << "          <fixed>false</fixed>\n"
        << "        </Marker>\n";
  out << "      </objects>\n    </MarkerSet>\n";
}

void writeAtomically(const std::string& text, const std::string& path) {
  io::AtomicFile file(path);
  if (std::fwrite(text.data(), 1, text.size(), file.stream()) != text.size())
    throw io::InputError(path + ": write failed");
  file.commit();
}

}  // namespace

void checkOsimNames(const Model& model, const MarkerSet& markers) {
  checkNames(model, weldedLinks(model));
  for (const MarkerDef& m : markers.markers) checkPathName(markers.source, "marker", m.name);
}

DisplayEllipsoid displayEllipsoid(const BodyInertia<double>& b) {
  // A solid ellipsoid of mass m and semi-axes r has principal moments m (r_j² + r_k²) / 5, so
  // r_i² = 5 (I_j + I_k − I_i) / (2 m); a body whose inertia no ellipsoid has (or that is
  // thinner than 5 mm) keeps 5 mm there.
  constexpr double kThinnest = 0.005;
  const Eigen::SelfAdjointEigenSolver<Mat3<double>> eig(b.inertia);
  DisplayEllipsoid e;
  e.axes = eig.eigenvectors();
  if (e.axes.determinant() < 0.0) e.axes.col(2) *= -1.0;
  const Vec3<double> I = eig.eigenvalues();
  for (int i = 0; i < 3; ++i) {
    const double r2 = 5.0 * (I[(i + 1) % 3] + I[(i + 2) % 3] - I[i]) / (2.0 * b.mass);
    e.radii[i] = std::max(kThinnest, std::isfinite(r2) && r2 > 0.0 ? std::sqrt(r2) : 0.0);
  }
  return e;
}

std::string toOsim(const Model& model, const Parameters<double>& params, const MarkerSet& markers,
                   const std::string& comment, const Vec3<double>& gravity) {
  checkInput(model, params, markers);
  const std::vector<std::string> welded = weldedLinks(model);
  checkOsimNames(model, markers);
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n";
  if (!comment.empty()) out << "<!-- " << xml::comment(comment) << " -->\n";
  out << "<OpenSimDocument Version=\"40000\">\n  <Model name=\"" << xml::escaped(model.name) << "\">\n"
      << "    <gravity>" << xml::vector(gravity) << "</gravity>\n"
      << "    <length_units>meters</length_units>\n    <force_units>N</force_units>\n";
  writeBodies(out, model, params, welded);
  writeJoints(out, model, params, welded);
  writeConstraints(out, model);
  writeMarkers(out, model, markers);
  out << "  </Model>\n</OpenSimDocument>\n";
  return out.str();
}

void saveOsim(const Model& model, const Parameters<double>& params, const MarkerSet& markers, const std::string& path,
              const std::string& comment) {
  writeAtomically(toOsim(model, params, markers, comment), path);
}

std::string toOsimExternalLoads(const Model& model, const std::vector<OsimExternalForce>& forces,
                                const std::string& data_file) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n<OpenSimDocument Version=\"40000\">\n"
      << "  <ExternalLoads name=\"externalloads\">\n    <objects>\n";
  for (const OsimExternalForce& f : forces) {
    if (!model.links.count(f.link) && f.link != model.root_link)
      throw ModelError(model.source + ": external load '" + f.name + "': body '" + f.link +
                       "' is not a link of the model");
    const std::string body = f.link == model.root_link ? "ground" : f.link;
    out << "      <ExternalForce name=\"" << xml::escaped(f.name) << "\">\n"
        << "        <applied_to_body>" << xml::escaped(body) << "</applied_to_body>\n"
        << "        <force_expressed_in_body>ground</force_expressed_in_body>\n"
        << "        <point_expressed_in_body>ground</point_expressed_in_body>\n"
        << "        <force_identifier>" << xml::escaped(f.name) << "_force_v</force_identifier>\n"
        << "        <point_identifier>" << xml::escaped(f.name) << "_point_p</point_identifier>\n"
        << "        <torque_identifier>" << xml::escaped(f.name) << "_torque_</torque_identifier>\n"
        << "        <data_source_name>" << xml::escaped(data_file) << "</data_source_name>\n"
        << "      </ExternalForce>\n";
  }
  out << "    </objects>\n    <datafile>" << xml::escaped(data_file) << "</datafile>\n"
      << "  </ExternalLoads>\n</OpenSimDocument>\n";
  return out.str();
}

void saveText(const std::string& text, const std::string& path) { writeAtomically(text, path); }

}  // namespace rea::model
