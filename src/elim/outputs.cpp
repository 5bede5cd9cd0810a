#include "rea/elim/outputs.hpp"

#include <stdexcept>

namespace rea::elim {

const std::vector<OutputFile>& outputFiles() {
  static const std::vector<OutputFile> files = {
      {"motion", "_rea.mot", false, "the REA's coordinates at the marker frames (OpenSim .mot, degrees)"},
      {"model_markers", "_rea_markers.trc", false, "the model's markers on the REA's motion (.trc)"},
      {"measured_markers", "_measured_markers.trc", false,
       "the measured markers the REA tracked, at its frames, in the model's frame (.trc: filtered, lab axes turned)"},
      {"marker_errors", "_rea_errors.csv", false, "distance of each model marker to the measured one, per frame (mm)"},
      {"ik_marker_errors", "_ik_errors.csv", false,
       "the same distances for the initial (IK) motion the REA started from, per frame (mm)"},
      {"residuals", "_residuals.sto", false, "the pelvis residual force and moment at every frame (rounding level)"},
      {"ik_residuals", "_ik_residuals.sto", false,
       "the residual the initial (IK) motion leaves under the loads, moment about the centre of mass"},
      {"ground_reactions", "_grf.sto", false,
       "the loads the REA applied: measured or registered tracks, and estimated_<foot> for unmeasured stances"},
      {"states", "_rea_states.sto", false, "q, q̇, q̈ at every frame, for OpenSim's tools"},
      {"segment_frames", "_segments.sto", false,
       "each body's origin (its joint centre, m) and orientation (quaternion) at every frame; summary.json `segments` "
       "gives their shapes"},
      {"joint_moments", "_joint_moments.sto", false,
       "net joint moments (N m) and forces (N) of the REA's motion, OpenSim's <coordinate>_moment / _force"},
      {"joint_moments_per_kg", "_joint_moments_per_kg.sto", false,
       "the same divided by the model's mass (N m/kg, N/kg)"},
      {"joint_powers", "_joint_powers.sto", false, "joint powers of the REA's motion, <coordinate>_power (W)"},
      {"ik_joint_moments", "_ik_joint_moments.sto", false,
       "net joint moments of the initial IK motion by plain inverse dynamics (the loads as measured)"},
      {"ik_joint_moments_per_kg", "_ik_joint_moments_per_kg.sto", false, "the same per kg"},
      {"ik_joint_powers", "_ik_joint_powers.sto", false, "joint powers of the initial IK motion (W)"},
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

const std::vector<StepOutputFile>& ikOutputFiles() {
  static const std::vector<StepOutputFile> files = {
      {"summary", "_summary.json", "always",
       "the step's figures: window, stances, marker errors per segment and marker, residual check, warnings"},
      {"motion", ".mot", "always", "the IK coordinates at the marker frames (OpenSim .mot, degrees)"},
      {"marker_errors", "_errors.csv", "always",
       "distance of each model marker to the raw measured one, per frame (mm)"},
      {"marker_errors_filtered", "_errors_filtered.csv", "trial.filter.markers_hz",
       "the same against the filtered markers (the IK targets)"},
      {"model_markers", "_markers.trc", "always", "the model's markers on the IK motion (.trc)"},
      {"refined_markers", "_markers_refined.yaml", "ik.refine_offsets",
       "the marker set with the listed offsets re-estimated"},
      {"report", "_report.txt", "always", "the human-readable report"},
  };
  return files;
}

const std::vector<StepOutputFile>& scaleOutputFiles() {
  static const std::vector<StepOutputFile> files = {
      {"summary", "_summary.json", "always",
       "the step's figures: mass, lengths and their checks, marker residuals, motion fit, warnings"},
      {"model", "", "scale.output.urdf", "the scaled model (URDF)"},
      {"markers", "", "scale.output.markers", "its calibrated marker set"},
      {"report", "", "scale.output.report", "the human-readable report"},
  };
  return files;
}

std::string stepOutputName(const std::vector<StepOutputFile>& files, const std::string& role, const std::string& stem) {
  for (const StepOutputFile& f : files)
    if (role == f.role) return stem + f.suffix;
  throw std::out_of_range("no output role '" + role + "'");
}

}  // namespace rea::elim
