#include "rea/elim/osim_export.hpp"

#include "rea/dynamics/coupling.hpp"
#include "rea/model/osim_writer.hpp"

namespace rea::elim {

io::Storage reaStates(const RunResult& r) {
  const dynamics::CoordinateReduction red(r.model);
  const int frames = int(r.rollout.q.rows()), n = r.model.nv();
  if (r.accelerations.rows() != frames || r.residuals.time.size() != frames)
    throw io::InputError("reaStates: the result has " + std::to_string(frames) + " frames but " +
                         std::to_string(r.accelerations.rows()) + " accelerations and " +
                         std::to_string(r.residuals.time.size()) + " residual times");
  io::Storage s;
  s.name = "REA states: coordinates, speeds and accelerations";
  for (const char* part : {"value", "speed", "acceleration"})
    for (const model::Joint& j : r.model.joints) s.labels.push_back("/jointset/" + j.name + "/" + j.name + "/" + part);
  s.time = r.residuals.time;
  s.data.resize(frames, 3 * n);
  VecX<double> full;
  for (int f = 0; f < frames; ++f) {
    red.expandPositions(VecX<double>(r.rollout.q.row(f).transpose()), full);
    s.data.block(f, 0, 1, n) = full.transpose();
    red.expandVelocities(VecX<double>(r.rollout.v.row(f).transpose()), full);
    s.data.block(f, n, 1, n) = full.transpose();
    red.expandVelocities(VecX<double>(r.accelerations.row(f).transpose()), full);  // no offset
    s.data.block(f, 2 * n, 1, n) = full.transpose();
  }
  return s;
}

std::string reaExternalLoadsXml(const RunResult& r, const std::string& grf_file) {
  std::vector<model::OsimExternalForce> forces;
  for (const io::AppliedForce& f : r.trial.loads.forces) {
    for (const char* col : {"_force_vx", "_point_px", "_torque_x"})
      if (r.ground_reactions.columnIndex(f.name + col) < 0)
        throw io::InputError(grf_file + ": no column '" + f.name + col + "' for load '" + f.name + "'");
    forces.push_back({f.name, f.body});
  }
  // Unmeasured stances' estimated loads (Eq. 1e): tracks "estimated_<foot>" on that foot.
  const std::string prefix = "estimated_", suffix = "_force_vx";
  for (const std::string& label : r.ground_reactions.labels)
    if (label.rfind(prefix, 0) == 0 && label.size() > prefix.size() + suffix.size() &&
        label.compare(label.size() - suffix.size(), suffix.size(), suffix) == 0) {
      const std::string name = label.substr(0, label.size() - suffix.size());
      forces.push_back({name, name.substr(prefix.size())});
    }
  return model::toOsimExternalLoads(r.model, forces, grf_file);
}

}  // namespace rea::elim
