#include "rea/rea/outputs.hpp"

#include <stdexcept>

namespace rea::rea {

const std::vector<OutputFile>& outputFiles() {
  static const std::vector<OutputFile> files = {
      {"motion", "_rea.mot", false, "the REA's coordinates at the marker frames (OpenSim .mot, degrees)"},
      {"model_markers", "_rea_markers.trc", false, "the model's markers on the REA's motion (.trc)"},
      {"marker_errors", "_rea_errors.csv", false, "distance of each model marker to the measured one, per frame (mm)"},
      {"residuals", "_residuals.sto", false, "the pelvis residual force and moment at every frame (rounding level)"},
      {"ik_residuals", "_ik_residuals.sto", false,
       "the residual the initial (IK) motion leaves under the loads, moment about the centre of mass"},
      {"ground_reactions", "_grf.sto", false,
       "the loads the REA applied: measured or registered tracks, and estimated_<foot> for unmeasured stances"},
      {"states", "_rea_states.sto", false, "q, q̇, q̈ at every frame, for OpenSim's tools"},
      {"external_loads", "_grf_external_loads.xml", false, "OpenSim ExternalLoads for the ground_reactions file"},
      {"report", "_report.txt", false, "the human-readable report"},
      {"calibrated_urdf", "_calibrated.urdf", true, "the calibrated model (URDF)"},
      {"calibrated_markers", "_calibrated_markers.yaml", true, "its marker set"},
      {"calibrated_osim", "_calibrated.osim", true, "the calibrated model for OpenSim"},
      {"parameters", "_parameters.csv", true, "each model parameter: initial, calibrated, bounds, % of bound used"},
  };
  return files;
}

std::string outputName(const std::string& role, const std::string& stem) {
  for (const OutputFile& f : outputFiles())
    if (role == f.role) return stem + f.suffix;
  throw std::out_of_range("no output role '" + role + "'");
}

}  // namespace rea::rea
