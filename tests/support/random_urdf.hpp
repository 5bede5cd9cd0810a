// Random kinematic trees as URDF text, for property tests: every joint type, arbitrary axes,
// origins with rpy, inertials with offset and rotated frames and full tensors, fixed joints to be
// merged, and massless links.
#pragma once

#include <Eigen/Geometry>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace rea::test {

struct RandomTreeOptions {
  int joints = 12;            // movable joints besides the optional 6-DOF root
  bool six_dof_root = false;  // 3 prismatic + 3 revolute joints from the world first
  bool fixed_links = true;    // add massive links on fixed joints (to be merged)
  unsigned seed = 1;
};

class RandomUrdf {
 public:
  explicit RandomUrdf(const RandomTreeOptions& o) : o_(o), rng_(o.seed) { out_.precision(17); }

  std::string build() {
    out_ << "<?xml version=\"1.0\"?>\n<robot name=\"random" << o_.seed << "\">\n";
    out_ << "  <link name=\"world\"/>\n";
    std::string base = "world";
    if (o_.six_dof_root) base = rootChain();
    massive_.push_back(base);
    for (int k = 0; k < o_.joints; ++k) {
      // A massless link always gets a child, so that M stays positive definite.
      const std::string parent = pending_massless_.empty() ? massive_[pick(massive_.size())] : pending_massless_;
      pending_massless_.clear();
      const std::string child = "body" + std::to_string(k);
      movableJoint("j" + std::to_string(k), parent, child);
      const bool massless = k + 1 < o_.joints && uniform(0.0, 1.0) < 0.1;
      link(child, massless ? 0.0 : uniform(0.3, 5.0));
      if (massless) pending_massless_ = child;
      massive_.push_back(child);
      if (o_.fixed_links && uniform(0.0, 1.0) < 0.25) {
        const std::string extra = child + "_fixed";
        out_ << "  <joint name=\"" << extra << "_joint\" type=\"fixed\"><parent link=\"" << child
             << "\"/><child link=\"" << extra << "\"/>" << origin() << "</joint>\n";
        link(extra, uniform(0.1, 2.0));
        massive_.push_back(extra);  // children may hang below a merged link too
      }
    }
    out_ << "</robot>\n";
    return out_.str();
  }

 private:
  std::string rootChain() {
    const char* names[6] = {"root_tx", "root_ty", "root_tz", "root_rz", "root_rx", "root_ry"};
    const char* axes[6] = {"1 0 0", "0 1 0", "0 0 1", "0 0 1", "1 0 0", "0 1 0"};
    std::string parent = "world";
    for (int k = 0; k < 6; ++k) {
      const std::string child = k < 5 ? std::string(names[k]) + "_link" : "root_body";
      out_ << "  <joint name=\"" << names[k] << "\" type=\"" << (k < 3 ? "prismatic" : "revolute")
           << "\"><parent link=\"" << parent << "\"/><child link=\"" << child << "\"/><axis xyz=\"" << axes[k] << "\"/>"
           << "<limit lower=\"-10\" upper=\"10\" effort=\"0\" velocity=\"0\"/></joint>\n";
      if (k < 5)
        out_ << "  <link name=\"" << child << "\"/>\n";
      else
        link(child, 10.0);
      parent = child;
    }
    return parent;
  }

  void movableJoint(const std::string& name, const std::string& parent, const std::string& child) {
    const double r = uniform(0.0, 1.0);
    const char* type = r < 0.6 ? "revolute" : (r < 0.8 ? "continuous" : "prismatic");
    out_ << "  <joint name=\"" << name << "\" type=\"" << type << "\"><parent link=\"" << parent << "\"/><child link=\""
         << child << "\"/>" << origin() << "<axis xyz=\"" << axis() << "\"/>";
    if (std::string(type) != "continuous") out_ << "<limit lower=\"-2\" upper=\"2\" effort=\"0\" velocity=\"0\"/>";
    out_ << "</joint>\n";
  }

  void link(const std::string& name, double mass) {
    out_ << "  <link name=\"" << name << "\">";
    if (mass > 0.0) {
      // Principal moments of a box (so the triangle inequality holds), rotated into a full tensor.
      const double a = uniform(0.05, 0.4), b = uniform(0.05, 0.4), c = uniform(0.05, 0.4);
      const Eigen::Vector3d d(b * b + c * c, a * a + c * c, a * a + b * b);
      const Eigen::Matrix3d R = randomRotation();
      const Eigen::Matrix3d I = R * (mass / 12.0 * d).asDiagonal() * R.transpose();
      out_ << "<inertial>" << origin() << "<mass value=\"" << mass << "\"/><inertia ixx=\"" << I(0, 0) << "\" iyy=\""
           << I(1, 1) << "\" izz=\"" << I(2, 2) << "\" ixy=\"" << I(0, 1) << "\" ixz=\"" << I(0, 2) << "\" iyz=\""
           << I(1, 2) << "\"/></inertial>";
    }
    out_ << "</link>\n";
  }

  std::string origin() {
    std::ostringstream s;
    s.precision(17);
    s << "<origin xyz=\"" << uniform(-0.3, 0.3) << " " << uniform(-0.3, 0.3) << " " << uniform(-0.3, 0.3) << "\" rpy=\""
      << uniform(-3, 3) << " " << uniform(-1.4, 1.4) << " " << uniform(-3, 3) << "\"/>";
    return s.str();
  }

  std::string axis() {
    std::ostringstream s;
    s.precision(17);
    if (uniform(0.0, 1.0) < 0.4) {
      const char* principal[3] = {"1 0 0", "0 1 0", "0 0 1"};
      return principal[pick(3)];
    }
    s << uniform(-1, 1) << " " << uniform(-1, 1) << " " << uniform(0.2, 1);  // unnormalized
    return s.str();
  }

  Eigen::Matrix3d randomRotation() {
    return Eigen::Quaterniond(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1), uniform(-1, 1))
        .normalized()
        .toRotationMatrix();
  }

  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  size_t pick(size_t n) { return std::uniform_int_distribution<size_t>(0, n - 1)(rng_); }

  RandomTreeOptions o_;
  std::mt19937 rng_;
  std::ostringstream out_;
  std::vector<std::string> massive_;
  std::string pending_massless_;
};

inline std::string randomTreeUrdf(const RandomTreeOptions& o) { return RandomUrdf(o).build(); }

}  // namespace rea::test
