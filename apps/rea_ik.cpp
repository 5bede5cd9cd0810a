// rea_ik: inverse kinematics of one trial from a YAML run config (see rea/prep/ik_config.hpp and
// rea/prep/trial.hpp for the schema). Writes <name>_ik.mot, <name>_ik_errors.csv,
// <name>_ik_markers.trc and <name>_ik_report.txt into output.dir, each whole or not at all.
#include <filesystem>
#include <fstream>
#include <iostream>

#include "rea/cli/args.hpp"
#include "rea/io/atomic_file.hpp"
#include "rea/prep/ik_config.hpp"

namespace {

const char* kUsage =
    "usage: rea_ik --config FILE.yaml\n"
    "  Solves inverse kinematics for the trial the config's `trial:` section describes with the\n"
    "  model and marker set of its `ik:` section; writes .mot, errors .csv, model-marker .trc and\n"
    "  a report into ik.output.dir.\n";

void writeText(const std::string& path, const std::string& text) {
  rea::io::AtomicFile f(path);
  std::fputs(text.c_str(), f.stream());
  f.commit();
}

int run(const rea::cli::Args& args) {
  const rea::config::ConfigNode root = rea::config::ConfigNode::load(args.required("config"));
  root.rejectUnknownKeys({"ik", "trial"});
  const rea::prep::IkRunConfig cfg = rea::prep::parseIkConfig(root["ik"]);
  rea::io::Warnings warnings;
  const rea::prep::Trial trial = rea::prep::loadTrial(root["trial"], &warnings);
  rea::prep::IkRunResult result = rea::prep::runIk(cfg, trial);
  result.warnings.insert(result.warnings.begin(), warnings.begin(), warnings.end());

  std::filesystem::create_directories(cfg.output_dir);
  const std::string stem = cfg.output_dir + "/" + cfg.output_name + "_ik";
  rea::prep::writeIkMot(result.sequence, stem + ".mot");
  rea::prep::writeIkErrorsCsv(result.sequence, stem + "_errors.csv");
  rea::prep::writeModelMarkersTrc(result.sequence, trial.markers.rate, stem + "_markers.trc");
  if (!cfg.refine_markers.empty())
    rea::model::saveMarkerSet(result.marker_set, stem + "_markers_refined.yaml",
                              "marker set with offsets of " + std::to_string(cfg.refine_markers.size()) +
                                  " markers re-estimated by rea_ik from " + trial.settings.markersFile);
  const std::string report = rea::prep::formatIkReport(cfg, trial, result);
  writeText(stem + "_report.txt", report);
  std::cout << report << "wrote " << stem << "{.mot,_errors.csv,_markers.trc,_report.txt}\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return rea::cli::runMain(argc, argv, kUsage, {"config"}, run); }
