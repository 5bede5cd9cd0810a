// rea_ik: inverse kinematics of one trial from a YAML run config (see rea/ik/ik_config.hpp and
// rea/trial/trial.hpp for the schema). Writes the files of rea::elim::ikOutputFiles() into
// output.dir as one set (io::OutputSet): all of them replace the previous run's, or none do.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "rea/cli/args.hpp"
#include "rea/io/atomic_file.hpp"
#include "rea/io/output_set.hpp"
#include "rea/model/urdf_loader.hpp"
#include "rea/ik/ik_config.hpp"
#include "rea/trial/undetermined.hpp"
#include "rea/elim/initial_motion.hpp"
#include "rea/elim/outputs.hpp"
#include "rea/elim/step_summaries.hpp"
#include "rea/cli/version.hpp"

namespace {

const char* kUsage =
    "usage: rea_ik --config FILE.yaml [--print-config]\n"
    "  Solves inverse kinematics for the trial the config's `trial:` section describes with the\n"
    "  model and marker set of its `ik:` section; writes .mot, errors .csv, model-marker .trc and\n"
    "  a report into ik.output.dir. --print-config prints the effective ik: and trial: sections\n"
    "  (defaults filled; their keys: docs/config.md) and exits.\n";

void writeText(const std::string& path, const std::string& text) {
  rea::io::AtomicFile f(path);
  std::fputs(text.c_str(), f.stream());
  f.commit();
}

/// IK that ran into NaN or inf (from input no lab produces) must not be written as a result.
void requireFiniteCoordinates(const rea::prep::IkSequence& seq, const std::string& markers_file) {
  for (Eigen::Index f = 0; f < seq.q.rows(); ++f)
    for (Eigen::Index c = 0; c < seq.q.cols(); ++c)
      if (!std::isfinite(seq.q(f, c)))
        throw rea::io::InputError(markers_file + ": frame " + std::to_string(f) +
                                  " (t = " + std::to_string(seq.times[f]) +
                                  " s): inverse kinematics gave a non-finite " + seq.coordinates[size_t(c)] +
                                  "; the markers of that frame are not usable (nothing was written)");
}

/// Writes undetermined coordinates as NaN (so no tool plots them as motion) and says so.
void markUndetermined(rea::prep::IkRunResult& result, const rea::prep::IkRunConfig& cfg,
                      const rea::prep::Trial& trial) {
  const rea::model::Model model = rea::model::loadUrdfFile(cfg.model_path);
  const std::vector<int> lost = rea::prep::undeterminedCoordinates(model, result.marker_set, trial.markers);
  if (lost.empty()) return;
  std::string names;
  for (int j : lost) {
    names += (names.empty() ? "" : ", ") + model.joints[size_t(j)].name;
    for (auto* seq : {&result.sequence, &result.raw}) seq->q.col(j).setConstant(NAN);
  }
  result.warnings.push_back(trial.settings.markersFile +
                            ": coordinates undetermined (no marker "
                            "of the segments they move is present in the window): " +
                            names + "; written as NaN in the .mot");
}

/// The marker set's feet, for stance detection over the whole trial and `auto` plates. A marker
/// set that does not load gives none here: runIk reports its error.
rea::prep::FootMarkers markerSetFeet(const rea::prep::IkRunConfig& cfg) {
  try {
    return rea::prep::footMarkers(rea::model::loadMarkerSet(cfg.marker_set_path));
  } catch (const std::exception&) {
    return {};
  }
}

int run(const rea::cli::Args& args) {
  const rea::config::ConfigNode root = rea::config::ConfigNode::load(args.required("config"));
  root.rejectUnknownKeys({"ik", "trial"});
  const rea::prep::IkRunConfig cfg = rea::prep::parseIkConfig(root["ik"]);
  const rea::prep::TrialSpec spec = rea::prep::parseTrialSpec(root["trial"]);
  if (args.has("print-config")) {
    std::cout << rea::prep::printIkConfig(cfg) << rea::prep::printTrialSpec(spec);
    return 0;
  }
  rea::io::Warnings warnings;
  const rea::prep::Trial trial = rea::prep::loadTrial(spec, markerSetFeet(cfg), &warnings);
  rea::prep::IkRunResult result = rea::prep::runIk(cfg, trial);
  result.warnings.insert(result.warnings.begin(), warnings.begin(), warnings.end());

  requireFiniteCoordinates(result.sequence, trial.settings.markersFile);
  markUndetermined(result, cfg, trial);
  // The residual the IK motion leaves under the loads, over the window (what the REA removes).
  const rea::elim::InitialResidualCheck check = rea::elim::checkIkMotion(
      rea::model::loadUrdfFile(cfg.model_path), result.marker_set, trial, result.sequence.q, result.plate_mass.mass_kg);
  result.warnings.insert(result.warnings.end(), check.warnings.begin(), check.warnings.end());
  // One result set: all of it replaces the previous run's outputs, or none of it does.
  rea::io::OutputSet out(cfg.output_dir);
  const std::string stem = cfg.output_name + "_ik";
  const auto& files = rea::elim::ikOutputFiles();
  rea::elim::StepFiles written;
  const auto path = [&](const std::string& role) {
    written.emplace_back(role, rea::elim::stepOutputName(files, role, stem));
    return out.add(written.back().second);
  };
  const std::string summary_path = path("summary");
  rea::prep::writeIkMot(result.sequence, path("motion"));
  rea::prep::writeIkErrorsCsv(result.raw, path("marker_errors"));  // against the file's markers
  if (trial.settings.markersHz > 0) rea::prep::writeIkErrorsCsv(result.sequence, path("marker_errors_filtered"));
  rea::prep::writeModelMarkersTrc(result.sequence, trial.markers.rate, path("model_markers"));
  if (!cfg.refine_markers.empty())
    rea::model::saveMarkerSet(result.marker_set, path("refined_markers"),
                              "marker set with offsets of " + std::to_string(cfg.refine_markers.size()) +
                                  " markers re-estimated by rea_ik from " + trial.settings.markersFile);
  const std::string report = rea::prep::formatIkReport(cfg, trial, result);
  writeText(path("report"), report);
  writeText(summary_path, rea::elim::formatIkSummaryJson(cfg, trial, result, trial.hasForces() ? &check : nullptr,
                                                         written, rea::cli::versionLine("rea_ik")));
  for (const rea::elim::StepOutputFile& f : files)  // the previous run's optional files go
    if (std::none_of(written.begin(), written.end(), [&](const auto& w) { return w.first == f.role; }))
      out.remove(stem + f.suffix);
  out.commit();
  std::cout << report << "wrote " << out.names().size() << " files into " << out.dir() << ":";
  for (const std::string& n : out.names()) std::cout << " " << n;
  std::cout << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return rea::cli::runMain(argc, argv, kUsage, {"config", "print-config"}, run); }
