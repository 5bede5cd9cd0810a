// The articulated-body model: a constant structure (Model) plus the calibratable numbers
// (Parameters<Scalar>) that every algorithm reads, so that joint origins, masses, centres of
// mass and inertias can be ceres::Jet design variables (paper, Mod 4) as easily as q and q̇.
#pragma once

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "rea/dynamics/spatial.hpp"
#include "rea/io/error.hpp"

namespace rea::model {

/// Raised for malformed or unsupported model input; the message names the file, the element
/// and what was expected. Control bytes in the message are escaped.
class ModelError : public std::runtime_error {
 public:
  explicit ModelError(const std::string& what) : std::runtime_error(io::escapeControlBytes(what)) {}
};

enum class JointType { Revolute, Prismatic };
/// Principal axes get cheaper joint transforms; General covers any other unit axis.
enum class AxisKind { X, Y, Z, General };

/// One movable joint. After fixed joints are merged, body i is the body that joint i moves, so
/// joints and bodies share one index. parent is the parent body's index, -1 for the world.
struct Joint {
  std::string name;
  std::string child_link;
  int parent = -1;
  JointType type = JointType::Revolute;
  Vec3<double> axis = Vec3<double>::UnitZ();
  AxisKind axis_kind = AxisKind::Z;
  double lower = -1e300;
  double upper = 1e300;
};

/// q[dependent] = multiplier * q[independent] + offset (URDF <mimic>; the paper's 2BJM-D).
struct Coupling {
  int dependent = -1;
  int independent = -1;
  double multiplier = 1.0;
  double offset = 0.0;
};

/// Where a URDF link ended up: the body it was merged into (-1 for the world) and its fixed pose
/// in that body's frame. Markers and contact points on merged links go through this.
struct LinkFrame {
  int body = -1;
  Se3<double> pose_in_body;
};

/// Joint placement in the parent body frame, as URDF <origin xyz rpy>. X is derived from xyz/rpy
/// by set(); algorithms read X only.
template <class S>
struct JointPlacement {
  Vec3<S> xyz = Vec3<S>::Zero();
  Vec3<S> rpy = Vec3<S>::Zero();
  Se3<S> X;

  void set(const Vec3<S>& xyz_in, const Vec3<S>& rpy_in) {
    xyz = xyz_in;
    rpy = rpy_in;
    X.R = rpyToMatrix(rpy);
    X.p = xyz;
  }
};

/// Body inertial parameters in the body frame: mass, centre of mass and the inertia tensor about
/// the centre of mass (ixx iyy izz ixy ixz iyz, products as tensor elements). spatial is the
/// derived inertia about the body origin that the algorithms read.
template <class S>
struct BodyInertia {
  S mass = S(0);
  Vec3<S> com = Vec3<S>::Zero();
  Mat3<S> inertia = Mat3<S>::Zero();
  SpatialInertia<S> spatial;

  void set(const S& m, const Vec3<S>& c, const Mat3<S>& I_com) {
    mass = m;
    com = c;
    inertia = I_com;
    spatial.m = m;
    spatial.h = m * c;
    const Mat3<S> C = skew(c);
    spatial.I = I_com - m * (C * C);
  }
};

/// The calibratable numbers of a model. The flat layout (toVector/fromVector) puts, for each
/// joint i, xyz then rpy (6 numbers), followed by, for each body i, mass, com xyz and
/// ixx iyy izz ixy ixz iyz (10 numbers): the order a design vector uses.
template <class S>
struct Parameters {
  static constexpr int kPerJoint = 6;
  static constexpr int kPerBody = 10;

  std::vector<JointPlacement<S>> joints;
  std::vector<BodyInertia<S>> bodies;

  int size() const { return kPerJoint * int(joints.size()) + kPerBody * int(bodies.size()); }
  static int jointOffset(int joint) { return kPerJoint * joint; }
  int bodyOffset(int body) const { return kPerJoint * int(joints.size()) + kPerBody * body; }
  /// bodyOffset for a model of n joints, without an instance.
  static int bodyOffsetFor(int n, int body) { return kPerJoint * n + kPerBody * body; }

  template <class T>
  Parameters<T> cast() const {
    Parameters<T> out;
    out.joints.resize(joints.size());
    out.bodies.resize(bodies.size());
    for (size_t i = 0; i < joints.size(); ++i)
      out.joints[i].set(joints[i].xyz.template cast<T>(), joints[i].rpy.template cast<T>());
    for (size_t i = 0; i < bodies.size(); ++i)
      out.bodies[i].set(T(bodies[i].mass), bodies[i].com.template cast<T>(), bodies[i].inertia.template cast<T>());
    return out;
  }

  void toVector(S* x) const {
    for (size_t i = 0; i < joints.size(); ++i) {
      S* o = x + jointOffset(int(i));
      for (int k = 0; k < 3; ++k) {
        o[k] = joints[i].xyz[k];
        o[3 + k] = joints[i].rpy[k];
      }
    }
    for (size_t i = 0; i < bodies.size(); ++i) {
      S* o = x + bodyOffset(int(i));
      const BodyInertia<S>& b = bodies[i];
      o[0] = b.mass;
      for (int k = 0; k < 3; ++k) o[1 + k] = b.com[k];
      o[4] = b.inertia(0, 0);
      o[5] = b.inertia(1, 1);
      o[6] = b.inertia(2, 2);
      o[7] = b.inertia(0, 1);
      o[8] = b.inertia(0, 2);
      o[9] = b.inertia(1, 2);
    }
  }

  /// Builds parameters for n joints (and n bodies) from a flat vector laid out as toVector.
  static Parameters fromVector(const S* x, int n) {
    Parameters p;
    p.joints.resize(n);
    p.bodies.resize(n);
    for (int i = 0; i < n; ++i) {
      const S* o = x + jointOffset(i);
      p.joints[i].set(Vec3<S>(o[0], o[1], o[2]), Vec3<S>(o[3], o[4], o[5]));
    }
    for (int i = 0; i < n; ++i) {
      const S* o = x + p.bodyOffset(i);
      Mat3<S> I;
      I << o[4], o[7], o[8], o[7], o[5], o[9], o[8], o[9], o[6];
      p.bodies[i].set(o[0], Vec3<S>(o[1], o[2], o[3]), I);
    }
    return p;
  }
};

/// Model structure: joints in topological order (parent < child), nominal parameters, couplings.
struct Model {
  std::string name;
  std::string source;  // file it was loaded from, for messages
  std::string root_link;
  std::vector<Joint> joints;
  Parameters<double> parameters;
  std::vector<Coupling> couplings;
  std::map<std::string, LinkFrame> links;
  std::vector<std::string> warnings;  // what was accepted but is suspect (load messages)

  int nv() const { return int(joints.size()); }
  /// Index of the movable joint with this URDF name; throws ModelError naming it otherwise.
  int jointIndex(const std::string& joint_name) const;
  /// The body (and fixed pose in it) a URDF link belongs to; throws ModelError otherwise.
  const LinkFrame& link(const std::string& link_name) const;
  /// True when joints 0..5 form a chain of 3 prismatic + 3 revolute joints from the world that
  /// carries every other joint: the 6-DOF root whose rows the REA eliminates residuals from.
  bool hasSixDofRoot() const;
  double totalMass() const;
  std::vector<std::string> coordinateNames() const;
};

}  // namespace rea::model
