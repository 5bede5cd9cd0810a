#include "rea/elim/layout.hpp"

#include "rea/io/error.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace rea::elim {

const char* groupName(VarGroup g) {
  static const char* names[kVarGroups] = {"initial_q", "initial_v",      "curves",           "gains", "mass", "inertia",
                                          "com",       "joint_position", "joint_orientation"};
  return names[int(g)];
}

std::string ModSwitches::label() const {
  std::string s;
  if (weights) s += '1';
  if (curves) s += '2';
  if (gains) s += '3';
  if (parameters) s += '4';
  return s.empty() ? "none" : s;
}

ModSwitches ModSwitches::parse(const std::string& text) {
  ModSwitches m;
  if (text == "none" || text == "0") return m;
  if (text.empty()) throw std::invalid_argument("expected digits 1-4, 0 or none, got nothing");
  for (char c : text) {
    bool* flag = c == '1'   ? &m.weights
                 : c == '2' ? &m.curves
                 : c == '3' ? &m.gains
                 : c == '4' ? &m.parameters
                            : nullptr;
    if (!flag) throw std::invalid_argument("expected digits 1-4, 0 or none, got '" + text + "'");
    if (*flag) throw std::invalid_argument("mod " + std::string(1, c) + " given twice in '" + text + "'");
    *flag = true;
  }
  return m;
}

void DesignLayout::add(VarGroup g, std::string name, int index, double initial, double lower, double upper,
                       double scale, bool logarithmic) {
  DesignVariable v;
  v.group = g;
  v.name = std::move(name);
  v.index = index;
  v.initial = initial;
  v.lower = lower;
  v.upper = upper;
  v.scale = scale;
  v.logarithmic = logarithmic;
  vars_.push_back(std::move(v));
  ++count_[int(g)];
}

namespace {

const char* kAxes[3] = {"x", "y", "z"};

}  // namespace

DesignLayout::DesignLayout(const model::Model& model, const dynamics::CoordinateReduction& reduction,
                           const ModSwitches& mods, const GainGroups& gains, const GainOptions& gain_options,
                           const Mod4Options& mod4, const DesignPoint& initial, const Eigen::VectorXd& curve_frames)
    : model_(model), mods_(mods), gains_(gains), gain_options_(gain_options), mod4_(mod4), base_(initial) {
  const int terms = initial.curves.terms();
  curve_basis_ = curve_frames.size() > 0
                     ? curveBasisChange(curve_frames, initial.curves.omega, initial.curves.harmonics)
                     : Eigen::MatrixXd::Identity(terms, terms);
  const Eigen::MatrixXd c0 = curve_frames.size() > 0
                                 ? Eigen::MatrixXd(curve_basis_.partialPivLu().solve(initial.curves.a.transpose()))
                                 : Eigen::MatrixXd(initial.curves.a.transpose());  // terms x n
  if (!mods.parameters) mod4_.hold_total_mass = false;                             // the model is used as given
  const int n = reduction.nReduced();
  base_flat_.resize(initial.params.size());
  initial.params.toVector(base_flat_.data());
  const std::vector<std::string> names = model.coordinateNames();
  std::vector<std::string> reduced_names;
  for (int i : reduction.independent()) reduced_names.push_back(names[i]);

  auto mark = [&](VarGroup g) { offset_[int(g)] = size(); };
  mark(VarGroup::InitialQ);
  for (int j = 0; j < n; ++j) add(VarGroup::InitialQ, "q0:" + reduced_names[j], j, initial.q0[j], -1e300, 1e300, 0.01);
  mark(VarGroup::InitialV);
  for (int j = 0; j < n; ++j) add(VarGroup::InitialV, "v0:" + reduced_names[j], j, initial.v0[j], -1e300, 1e300, 0.1);
  mark(VarGroup::Curve);
  if (mods.curves)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < terms; ++k)
        add(VarGroup::Curve, (curve_frames.size() ? "c" : "a") + std::to_string(k) + ":" + reduced_names[j],
            j * terms + k, c0(k, j), -1e300, 1e300, 1.0);
  mark(VarGroup::Gain);
  if (mods.gains)
    for (int g = 0; g < gains.size(); ++g)
      add(VarGroup::Gain, "kp:" + gains.names[g], g, gain_options.initial_kp, gain_options.lower_kp,
          gain_options.upper_kp, 100.0, /*logarithmic=*/true);

  // Mod 4: parameters of bodies with mass, then the configured joints' origins.
  std::vector<int> massive;
  for (int b = 0; b < model.nv(); ++b)
    if (initial.params.bodies[b].mass > 0.0) massive.push_back(b);
  mass_bodies_ = massive;
  total_mass_ = mod4.total_mass_kg > 0.0 ? mod4.total_mass_kg : model.totalMass();
  mark(VarGroup::Mass);
  auto bodyIndex = [&](int b, int k) { return model::Parameters<double>::bodyOffsetFor(model.nv(), b) + k; };
  if (mods.parameters)
    for (int b : massive) {
      const double m = initial.params.bodies[b].mass;
      add(VarGroup::Mass, "mass:" + model.joints[b].child_link, bodyIndex(b, 0), m, m * (1 - mod4.mass_fraction),
          m * (1 + mod4.mass_fraction), std::max(m, 1e-3));
    }
  mark(VarGroup::Inertia);
  if (mods.parameters)
    for (int b : massive)
      for (int k = 0; k < 3; ++k) {
        const double I = initial.params.bodies[b].inertia(k, k);
        add(VarGroup::Inertia, std::string("I") + kAxes[k] + kAxes[k] + ":" + model.joints[b].child_link,
            bodyIndex(b, 4 + k), I, I * (1 - mod4.inertia_fraction), I * (1 + mod4.inertia_fraction),
            std::max(std::abs(I), 1e-6));
      }
  mark(VarGroup::Com);
  if (mods.parameters)
    for (int b : massive)
      for (int k = 0; k < 3; ++k) {
        const double c = initial.params.bodies[b].com[k];
        add(VarGroup::Com, std::string("com_") + kAxes[k] + ":" + model.joints[b].child_link, bodyIndex(b, 1 + k), c,
            c - mod4.com_m, c + mod4.com_m, 0.001);
      }
  std::vector<int> joints;
  if (mods.parameters)
    for (const std::string& name : mod4.joints) {
      bool found = false;
      for (int i = 0; i < model.nv(); ++i)
        if (model.joints[i].name == name) {
          joints.push_back(i);
          found = true;
        }
      if (!found && !mod4.joints_where.empty())
        throw io::InputError(mod4.joints_where + ": joint '" + name + "' is not a coordinate of the model");
      if (!found) continue;  // a model without that joint (the list is the paper's default)
    }
  mark(VarGroup::JointPosition);
  for (int i : joints)
    for (int k = 0; k < 3; ++k) {
      const double x = initial.params.joints[i].xyz[k];
      add(VarGroup::JointPosition, std::string("origin_") + kAxes[k] + ":" + model.joints[i].name,
          model::Parameters<double>::jointOffset(i) + k, x, x - mod4.joint_position_m, x + mod4.joint_position_m,
          0.001);
    }
  mark(VarGroup::JointOrientation);
  static const char* kRpy[3] = {"roll", "pitch", "yaw"};
  for (int i : joints)
    for (int k = 0; k < 3; ++k) {
      const double r = initial.params.joints[i].rpy[k];
      add(VarGroup::JointOrientation, std::string("origin_") + kRpy[k] + ":" + model.joints[i].name,
          model::Parameters<double>::jointOffset(i) + 3 + k, r, r - mod4.joint_orientation_rad,
          r + mod4.joint_orientation_rad, 0.01);
    }
}

Eigen::MatrixXd curveBasisChange(const Eigen::VectorXd& frame_times, double omega, int harmonics) {
  const int terms = curveTerms(harmonics);
  Eigen::MatrixXd Phi2(frame_times.size(), terms);
  Eigen::VectorXd phi(terms), Phi1(terms), P2(terms);
  for (int f = 0; f < frame_times.size(); ++f) {
    curveBasis(frame_times[f], omega, harmonics, phi.data(), Phi1.data(), P2.data());
    Phi2.row(f) = P2.transpose();
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Phi2, Eigen::ComputeThinV);
  const Eigen::VectorXd sigma = svd.singularValues();
  const double floor = 1e-9 * sigma[0];
  return svd.matrixV() * sigma.cwiseMax(floor).cwiseInverse().asDiagonal();
}

Eigen::VectorXd DesignLayout::initialVector() const {
  Eigen::VectorXd p(size());
  for (int i = 0; i < size(); ++i) p[i] = vars_[i].initial;
  return p;
}

void DesignLayout::scatter(const Eigen::VectorXd& p, DesignPoint& out) const {
  const int n = base_.q0.size();
  out.q0 = p.segment(offset(VarGroup::InitialQ), n);
  out.v0 = p.segment(offset(VarGroup::InitialV), n);
  out.curves = base_.curves;
  if (mods_.curves)
    for (int j = 0; j < n; ++j)
      out.curves.a.row(j) =
          (curve_basis_ * p.segment(offset(VarGroup::Curve) + j * curve_basis_.cols(), curve_basis_.cols()))
              .transpose();
  out.kp.resize(n);
  out.kv.resize(n);
  for (int j = 0; j < n; ++j) {
    if (mods_.gains) {
      out.kp[j] = p[offset(VarGroup::Gain) + gains_.group_of[j]];
      out.kv[j] = criticalVelocityGain(out.kp[j]);  // Eq. 4
    } else {
      out.kp[j] = gain_options_.fixed_kp;
      out.kv[j] = gain_options_.fixed_kv;
    }
  }
  std::vector<double> flat;
  scatterParameters(p.data() + paramOffset(), flat, out.params);
}

std::vector<std::pair<std::string, int>> DesignLayout::counts() const {
  std::vector<std::pair<std::string, int>> c;
  for (int g = 0; g < kVarGroups; ++g) c.emplace_back(groupName(VarGroup(g)), count_[g]);
  return c;
}

std::string DesignLayout::summary() const {
  std::ostringstream s;
  s << "design variables: " << size() << " (mods " << mods_.label() << ") =";
  bool first = true;
  for (int g = 0; g < kVarGroups; ++g) {
    if (count_[g] == 0) continue;
    s << (first ? " " : " + ") << groupName(VarGroup(g)) << " " << count_[g];
    first = false;
  }
  s << "\n";
  return s.str();
}

}  // namespace rea::elim
