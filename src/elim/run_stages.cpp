#include "run_stages.hpp"

#include "rea/ik/ik_run.hpp"

namespace rea::elim::detail {

prep::IkSequence sequenceFrom(const model::Model& model, const std::vector<TrackedMarker>& markers,
                              const io::MarkerTable& table, const Eigen::MatrixXd& q_full) {
  prep::IkSequence s;
  s.coordinates = model.coordinateNames();
  for (const model::Joint& j : model.joints) s.rotational.push_back(j.type == model::JointType::Revolute);
  s.times = table.times;
  s.q = q_full;
  for (const TrackedMarker& m : markers) {
    s.markers.push_back(m.name);
    s.groups.push_back(m.group);
  }
  const int frames = table.numFrames(), M = int(markers.size());
  s.errors.resize(frames, M);
  s.model_markers.resize(frames, 3 * M);
  dynamics::Data<double> data(model);
  for (int f = 0; f < frames; ++f) {
    const Eigen::VectorXd q = q_full.row(f).transpose();
    dynamics::forwardKinematics(model, model.parameters, data, q);
    for (int k = 0; k < M; ++k) {
      const Vec3<double> x = dynamics::pointPosition(data, markers[k].body, markers[k].offset);
      s.model_markers.block<1, 3>(f, 3 * k) = x.transpose();
      const Eigen::Vector3d meas = table.frames[f].col(markers[k].column);
      s.errors(f, k) = meas.allFinite() ? (x - meas).norm() : NAN;
    }
  }
  return s;
}

void addWarnings(std::vector<RunWarning>& to, const std::string& code, const std::vector<std::string>& from) {
  for (const std::string& m : from) to.push_back({code, m});
}

}  // namespace rea::elim::detail
