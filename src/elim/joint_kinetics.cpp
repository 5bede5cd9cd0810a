#include "rea/elim/joint_kinetics.hpp"

#include "rea/dynamics/algorithms.hpp"

namespace rea::elim {

JointKinetics jointKinetics(const model::Model& model, const model::Parameters<double>& params,
                            const Eigen::MatrixXd& q, const Eigen::MatrixXd& qd, const Eigen::MatrixXd& qdd,
                            const std::vector<dynamics::Wrenches<double>>& loads, const Eigen::Vector3d& gravity) {
  const int frames = int(q.rows()), nv = model.nv();
  JointKinetics out{Eigen::MatrixXd(frames, nv), Eigen::MatrixXd(frames, nv)};
  dynamics::Data<double> data(model);
  for (int f = 0; f < frames; ++f) {
    const Eigen::VectorXd qf = q.row(f).transpose(), vf = qd.row(f).transpose(), af = qdd.row(f).transpose();
    dynamics::inverseDynamics<double>(model, params, data, qf, vf, af, gravity, loads[size_t(f)]);
    out.tau.row(f) = data.tau.transpose();
    out.power.row(f) = data.tau.cwiseProduct(vf).transpose();
  }
  return out;
}

io::Storage jointMomentsStorage(const model::Model& model, const Eigen::VectorXd& times, const Eigen::MatrixXd& tau,
                                const std::string& what, double per_kg) {
  io::Storage s;
  s.name = what;
  s.time = times;
  s.data = per_kg > 0.0 ? Eigen::MatrixXd(tau / per_kg) : tau;
  for (const model::Joint& j : model.joints)
    s.labels.push_back(j.name + (j.type == model::JointType::Prismatic ? "_force" : "_moment"));
  return s;
}

io::Storage jointPowersStorage(const model::Model& model, const Eigen::VectorXd& times, const Eigen::MatrixXd& power,
                               const std::string& what) {
  io::Storage s;
  s.name = what;
  s.time = times;
  s.data = power;
  for (const model::Joint& j : model.joints) s.labels.push_back(j.name + "_power");
  return s;
}

}  // namespace rea::elim
