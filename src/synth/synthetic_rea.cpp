#include "rea/synth/synthetic_rea.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <stdexcept>

#include "rea/dynamics/algorithms.hpp"
#include "rea/io/atomic_file.hpp"
#include "rea/io/trc.hpp"
#include "rea/model/urdf_writer.hpp"
#include "rea/synth/synthetic.hpp"

namespace rea::prep {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
/// Loads that leave a larger root residual are not consistent with the model (N, N m).
constexpr double kResidualLimit = 1e-9;

int findJoint(const model::Model& model, const std::string& name) {
  for (int i = 0; i < model.nv(); ++i)
    if (model.joints[i].name == name) return i;
  return -1;
}

/// x as a whole number of samples, or invalid_argument naming it.
long wholeSamples(double x, const char* what) {
  const double r = std::round(x);
  if (std::abs(x - r) > 1e-6 || r < 0)
    throw std::invalid_argument(std::string("synthetic REA trial: ") + what + " must be a whole number of samples");
  return long(r);
}

/// The leading foot's share over its double support (u = 0..1): from `start` to 1 - `end`.
double cosineRamp(double u, double start, double end) {
  return start + (1.0 - start - end) * 0.5 * (1.0 - std::cos(kPi * u));
}

double phaseOf(double phi) { return phi - std::floor(phi); }

}  // namespace

// ------------------------------------------------------------------ the true parameters

model::Parameters<double> perturbParameters(const model::Model& model, const PerturbationOptions& o) {
  std::mt19937_64 rng(o.seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto u3 = [&] {
    const double x = u(rng), y = u(rng);
    return Vec3<double>(x, y, u(rng));
  };
  model::Parameters<double> p = model.parameters;
  for (model::BodyInertia<double>& b : p.bodies) {
    if (!(b.mass > 0)) continue;
    const double mass = b.mass * (1.0 + o.mass_frac * u(rng));
    const Vec3<double> com = b.com + o.com_m * u3();
    Mat3<double> inertia = b.inertia;
    for (int k = 0; k < 3; ++k) inertia(k, k) *= 1.0 + o.inertia_frac * u(rng);
    b.set(mass, com, inertia);
  }
  for (const std::string& name : o.joints) {
    const int j = findJoint(model, name);
    if (j < 0) continue;
    model::JointPlacement<double>& jp = p.joints[j];
    const Vec3<double> xyz = jp.xyz + o.joint_xyz_m * u3();
    jp.set(xyz, jp.rpy + o.joint_rpy_deg * kDeg * u3());
  }
  return p;
}

// ------------------------------------------------------------------ ground reactions

double rightFootShare(double phi, const ContactSchedule& s) {
  const double ph = phaseOf(phi), ds = s.double_support, ls = s.left_strike;
  if (ph < ds) return cosineRamp(ph / ds, s.strike_share, s.lift_share);  // right leads, left trails
  if (ph < ls) return 1.0;
  if (ph < ls + ds) return 1.0 - cosineRamp((ph - ls) / ds, s.strike_share, s.lift_share);
  return 0.0;
}

std::pair<bool, bool> footInStance(double phi, const ContactSchedule& s) {
  const double ph = phaseOf(phi);
  return {ph < s.left_strike + s.double_support, ph >= s.left_strike || ph < s.double_support};
}

Vec6<double> requiredGroundWrench(const model::Model& model, const model::Parameters<double>& params,
                                  dynamics::Data<double>& data, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                  const Eigen::VectorXd& qdd, const Vec3<double>& gravity) {
  dynamics::rootRows(model, params, data, q, qd, gravity, dynamics::Wrenches<double>{});
  const Vec6<double> root_forces = data.root_A * qdd + data.root_b;
  return dynamics::rootWrench(data, root_forces);
}

FootLoadSample distributeGroundWrench(const Vec6<double>& wrench, const Vec3<double> nominal[2], double alpha_r) {
  const Vec3<double> n = wrench.head<3>(), f = wrench.tail<3>();
  if (!(f.y() > 0))
    throw std::domain_error("synthetic ground reactions: the motion needs a vertical ground force of " +
                            std::to_string(f.y()) + " N (expected > 0)");
  const double alpha[2] = {alpha_r, 1.0 - alpha_r};
  // The resultant's point on the floor, p = (px, 0, pz), and the free moment: p x f has the
  // components (-pz fy, pz fx - px fz, px fy), matched to n.
  const double px = n.z() / f.y(), pz = -n.x() / f.y();
  const double tau_y = n.y() - pz * f.x() + px * f.z();
  const Vec3<double> c = alpha[0] * nominal[0] + alpha[1] * nominal[1];
  FootLoadSample out;
  out.offset = Vec3<double>(px - c.x(), 0.0, pz - c.z());
  for (int i = 0; i < 2; ++i) {
    out.force[i] = alpha[i] * f;
    out.point[i] = alpha[i] > 0 ? Vec3<double>(nominal[i] + out.offset) : nominal[i];
    out.torque[i] = Vec3<double>(0.0, alpha[i] * tau_y + 0.0, 0.0);  // + 0.0: no "-0" in files
  }
  return out;
}

double rootResidualWithLoads(const model::Model& model, const model::Parameters<double>& params,
                             dynamics::Data<double>& data, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                             const Eigen::VectorXd& qdd, const Vec3<double>& gravity, const FootLoadSample& loads,
                             const int bodies[2]) {
  dynamics::Wrenches<double> w(2);
  for (int i = 0; i < 2; ++i) {
    w[i].body = bodies[i];
    w[i].force = loads.force[i];
    w[i].point = loads.point[i];
    w[i].moment = loads.torque[i];
  }
  dynamics::rootRows(model, params, data, q, qd, gravity, w);
  return (data.root_A * qdd + data.root_b).cwiseAbs().maxCoeff();
}

// ------------------------------------------------------------------ trials

namespace {

void checkOptions(const ReaTrialOptions& o) {
  if (!(o.period_s > 0) || !(o.cycles > 0) || !(o.lead_s >= 0) || !(o.marker_rate_hz > 0) || !(o.force_rate_hz > 0) ||
      !(o.noise_mm >= 0) || !std::isfinite(o.speed_m_s))
    throw std::invalid_argument(
        "synthetic REA trial: period, cycles and rates must be positive, lead and noise "
        "non-negative");
  const ContactSchedule& s = o.schedule;
  if (!(s.double_support > 0) || !(s.left_strike > s.double_support) || !(s.left_strike + s.double_support < 1.0) ||
      !(s.strike_share >= 0 && s.lift_share >= 0 && s.strike_share + s.lift_share < 1))
    throw std::invalid_argument("synthetic REA trial: contact schedule out of range");
  for (double rate : {o.marker_rate_hz, o.force_rate_hz}) {
    wholeSamples(o.period_s * rate, "the period");
    wholeSamples(o.lead_s * rate, "the lead-in");
  }
}

SyntheticOptions motionOptions(const ReaTrialOptions& o) {
  SyntheticOptions s;
  s.period_s = o.period_s;
  s.speed_m_s = o.speed_m_s;
  s.noise_mm = o.noise_mm;
  s.seed = o.seed;
  return s;
}

/// A foot's nominal centre of pressure: its calcn point, projected on the floor.
struct FootPoint {
  int body;
  Vec3<double> local;
};

FootPoint footPoint(const model::Model& model, const std::string& link, Vec3<double> local) {
  const model::LinkFrame& lf = model.link(link);
  return {lf.body, lf.pose_in_body.R * local + lf.pose_in_body.p};
}

void computeLoads(const model::Model& model, const ReaTrialOptions& o, double height, ReaTrial& out) {
  const long n_lead = wholeSamples(o.lead_s * o.force_rate_hz, "the lead-in");
  const long n_period = wholeSamples(o.period_s * o.force_rate_hz, "the period");
  const long n_total = n_lead + long(std::floor(o.cycles * double(n_period) + 1e-9)) + 1;
  Vec3<double> left_local = o.cop_in_calcn;
  left_local.z() = -left_local.z();
  const FootPoint feet[2] = {footPoint(model, o.right_foot, o.cop_in_calcn), footPoint(model, o.left_foot, left_local)};
  const int bodies[2] = {feet[0].body, feet[1].body};
  const SyntheticOptions motion = motionOptions(o);
  dynamics::Data<double> data(model);

  out.loads.times.resize(n_total);
  const char* names[2] = {"right", "left"};
  const std::string* links[2] = {&o.right_foot, &o.left_foot};
  for (int i = 0; i < 2; ++i) {
    io::AppliedForce f;
    f.name = names[i];
    f.body = *links[i];
    f.force = f.point = f.torque = Eigen::Matrix3Xd::Zero(3, n_total);
    out.loads.forces.push_back(f);
  }
  for (long k = 0; k < n_total; ++k) {
    const double tau = double(k - n_lead) / o.force_rate_hz;  // motion time, 0 at heel strike
    // The schedule's phase from whole samples, so strikes land exactly on samples.
    const long in_cycle = ((k - n_lead) % n_period + n_period) % n_period;
    const double phase = double(in_cycle) / double(n_period);
    const GaitState g = gaitState(model, tau, motion, height);
    const Vec6<double> W = requiredGroundWrench(model, model.parameters, data, g.q, g.qd, g.qdd, o.gravity);
    Vec3<double> nominal[2];
    for (int i = 0; i < 2; ++i) {
      nominal[i] = dynamics::pointPosition(data, feet[i].body, feet[i].local);
      nominal[i].y() = 0.0;
    }
    const FootLoadSample s = distributeGroundWrench(W, nominal, rightFootShare(phase, o.schedule));
    const double residual =
        rootResidualWithLoads(model, model.parameters, data, g.q, g.qd, g.qdd, o.gravity, s, bodies);
    out.max_root_residual = std::max(out.max_root_residual, residual);
    out.max_cop_offset_m = std::max(out.max_cop_offset_m, s.offset.norm());
    out.loads.times[k] = double(k) / o.force_rate_hz;
    for (int i = 0; i < 2; ++i) {
      out.loads.forces[i].force.col(k) = s.force[i];
      out.loads.forces[i].point.col(k) = s.point[i];
      out.loads.forces[i].torque.col(k) = s.torque[i];
    }
  }
  if (!(out.max_root_residual < kResidualLimit))
    throw std::domain_error("synthetic ground reactions leave a root residual of " +
                            std::to_string(out.max_root_residual) + " (expected < 1e-9)");
}

void computeMarkers(const model::Model& model, const model::MarkerSet& set, const ReaTrialOptions& o, double height,
                    ReaTrial& out) {
  std::vector<int> dyn;
  for (size_t i = 0; i < set.markers.size(); ++i)
    if (!set.markers[i].static_only) dyn.push_back(int(i));
  const long n_lead = wholeSamples(o.lead_s * o.marker_rate_hz, "the lead-in");
  const long n_period = wholeSamples(o.period_s * o.marker_rate_hz, "the period");
  const long frames = n_lead + long(std::floor(o.cycles * double(n_period) + 1e-9)) + 1;
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> gauss(0.0, o.noise_mm * 1e-3);
  const SyntheticOptions motion = motionOptions(o);

  io::MarkerTable& t = out.markers;
  for (int m : dyn) t.names.push_back(set.markers[m].name);
  t.rate = o.marker_rate_hz;
  t.firstFrame = 1;
  t.sourceUnits = "m";
  t.times.resize(frames);
  out.truth.name = o.name + "_truth";
  out.truth.labels = model.coordinateNames();
  out.truth.time.resize(frames);
  out.truth.data.resize(frames, model.nv());
  out.truth.inDegrees = out.truth.inDegreesGiven = true;
  for (long f = 0; f < frames; ++f) {
    const double tau = double(f - n_lead) / o.marker_rate_hz;
    const Eigen::VectorXd q = gaitState(model, tau, motion, height).q;
    Eigen::Matrix3Xd p = markerPositions(model, set, dyn, q);
    if (o.noise_mm > 0)
      for (long c = 0; c < p.cols(); ++c)
        for (int r = 0; r < 3; ++r) p(r, c) += gauss(rng);
    t.frames.push_back(p);
    t.times[f] = out.truth.time[f] = double(f) / o.marker_rate_hz;
    for (int i = 0; i < model.nv(); ++i)
      out.truth.data(f, i) = model.joints[i].type == model::JointType::Revolute ? q[i] / kDeg : q[i];
  }
}

}  // namespace

ReaTrial generateReaTrial(const model::Model& truth_model, const model::MarkerSet& set, const ReaTrialOptions& o) {
  checkOptions(o);
  if (!truth_model.hasSixDofRoot()) throw std::invalid_argument("synthetic REA trial: the model needs a 6-DOF root");
  set.checkAgainst(truth_model);
  ReaTrial out;
  out.name = o.name;
  out.period_s = o.period_s;
  out.heel_strike_s = o.lead_s;
  const double height = standingPelvisHeight(truth_model, set, motionOptions(o));
  computeLoads(truth_model, o, height, out);
  computeMarkers(truth_model, set, o, height, out);
  return out;
}

io::Storage groundReactionStorage(const ReaTrial& trial) {
  io::Storage s;
  s.name = trial.name + "_grf";
  s.time = trial.loads.times;
  const char* prefix[2] = {"", "1_"};
  std::vector<const Eigen::Matrix3Xd*> columns;  // OpenSim's order: forces and points, torques
  for (int i = 0; i < 2; ++i) {
    for (const char* a : {"x", "y", "z"}) s.labels.push_back(std::string(prefix[i]) + "ground_force_v" + a);
    for (const char* a : {"x", "y", "z"}) s.labels.push_back(std::string(prefix[i]) + "ground_force_p" + a);
    columns.push_back(&trial.loads.forces[i].force);
    columns.push_back(&trial.loads.forces[i].point);
  }
  for (int i = 0; i < 2; ++i) {
    for (const char* a : {"x", "y", "z"}) s.labels.push_back(std::string(prefix[i]) + "ground_torque_" + a);
    columns.push_back(&trial.loads.forces[i].torque);
  }
  s.data.resize(s.time.size(), long(3 * columns.size()));
  for (size_t c = 0; c < columns.size(); ++c) s.data.middleCols(long(3 * c), 3) = columns[c]->transpose();
  return s;
}

std::string externalLoadsXml(const ReaTrial& trial, const std::string& mot_file) {
  std::string x =
      "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n"
      "<OpenSimDocument Version=\"30000\">\n"
      "  <ExternalLoads name=\"" +
      trial.name + "_grf\">\n    <objects>\n";
  const char* prefix[2] = {"", "1_"};
  for (int i = 0; i < 2; ++i) {
    const io::AppliedForce& f = trial.loads.forces[i];
    const std::string p = prefix[i];
    x += "      <ExternalForce name=\"" + f.name +
         "\">\n"
         "        <applied_to_body>" +
         f.body +
         "</applied_to_body>\n"
         "        <force_expressed_in_body>ground</force_expressed_in_body>\n"
         "        <point_expressed_in_body>ground</point_expressed_in_body>\n"
         "        <force_identifier>" +
         p +
         "ground_force_v</force_identifier>\n"
         "        <point_identifier>" +
         p +
         "ground_force_p</point_identifier>\n"
         "        <torque_identifier>" +
         p +
         "ground_torque_</torque_identifier>\n"
         "        <data_source_name>Unassigned</data_source_name>\n"
         "      </ExternalForce>\n";
  }
  x += "    </objects>\n    <groups />\n    <datafile>" + mot_file +
       "</datafile>\n"
       "  </ExternalLoads>\n</OpenSimDocument>\n";
  return x;
}

namespace {

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string truthParameterCsv(const model::Model& nominal, const model::Parameters<double>& truth) {
  std::vector<double> xn(size_t(nominal.parameters.size())), xt(size_t(truth.size()));
  nominal.parameters.toVector(xn.data());
  truth.toVector(xt.data());
  static const char* joint_names[6] = {"x", "y", "z", "roll", "pitch", "yaw"};
  static const char* body_names[10] = {"mass", "com_x", "com_y", "com_z", "ixx", "iyy", "izz", "ixy", "ixz", "iyz"};
  std::string s = "kind,name,parameter,nominal,true\n";
  for (int i = 0; i < nominal.nv(); ++i)
    for (int k = 0; k < 6; ++k) {
      const size_t at = size_t(truth.jointOffset(i) + k);
      s += "joint," + nominal.joints[i].name + "," + joint_names[k] + "," + num(xn[at]) + "," + num(xt[at]) + "\n";
    }
  for (int i = 0; i < nominal.nv(); ++i)
    for (int k = 0; k < 10; ++k) {
      const size_t at = size_t(truth.bodyOffset(i) + k);
      s += "body," + nominal.joints[i].child_link + "," + body_names[k] + "," + num(xn[at]) + "," + num(xt[at]) + "\n";
    }
  return s;
}

void writeText(const std::string& path, const std::string& text) {
  io::AtomicFile file(path);
  if (std::fwrite(text.data(), 1, text.size(), file.stream()) != text.size())
    throw io::InputError(path + ": write failed");
  file.commit();
}

}  // namespace

void writeReaSubject(const model::Model& nominal, const model::Parameters<double>& truth,
                     const std::vector<ReaTrial>& trials, const std::string& dir) {
  const std::string urdf = model::toUrdf(nominal, truth,
                                         "the REA synthetic subject's true model (rea_synth --rea): " + nominal.name +
                                             " with perturbed inertias, centres of mass and lower-body joint origins");
  const std::string csv = truthParameterCsv(nominal, truth);
  std::vector<io::Storage> grf;
  std::vector<std::string> xml;
  for (const ReaTrial& t : trials) {
    grf.push_back(groundReactionStorage(t));
    xml.push_back(externalLoadsXml(t, t.name + "_grf.mot"));
  }
  std::filesystem::create_directories(dir);
  const std::filesystem::path d(dir);
  for (size_t k = 0; k < trials.size(); ++k) {
    const ReaTrial& t = trials[k];
    io::writeTrc((d / (t.name + ".trc")).string(), t.markers, 5);
    io::writeStorage((d / (t.name + "_grf.mot")).string(), grf[k], 12);
    writeText((d / (t.name + "_grf.xml")).string(), xml[k]);
    io::writeStorage((d / (t.name + "_truth.mot")).string(), t.truth);
  }
  writeText((d / "true_model.urdf").string(), urdf);
  writeText((d / "truth_parameters.csv").string(), csv);
}

}  // namespace rea::prep
