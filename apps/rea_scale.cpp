// rea_scale: static calibration. Reads a config's `scale:` section, fits the subject's model to
// the static trial (or to a motion trial), writes the URDF, the calibrated marker set and a
// report as one result set (io::OutputSet: all replace the previous run's, or none do).
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

#include "rea/cli/args.hpp"
#include "rea/config/config.hpp"
#include "rea/io/atomic_file.hpp"
#include "rea/io/error.hpp"
#include "rea/io/output_set.hpp"
#include "rea/model/model.hpp"
#include "rea/scale/scale.hpp"
#include "rea/cli/version.hpp"
#include "rea/elim/outputs.hpp"
#include "rea/elim/step_summaries.hpp"

namespace {

const char* kUsage =
    "usage: rea_scale --config FILE.yaml [--print-config]\n"
    "Static calibration from the config's `scale:` section: joint centres (hip by Harrington\n"
    "et al. 2007), segment lengths, mass, a de Leva full-body model for them, and marker offsets\n"
    "from a pose fit to the static trial. Without one (scale.motion_trial): a standing span of\n"
    "the motion trial, or else medians of per-frame lengths and a multi-frame pose fit with\n"
    "offsets shared by all frames. Writes scale.output.{urdf, markers, report}. --print-config\n"
    "prints the effective scale: section (its keys: docs/config.md) and exits.\n";

void ensureParent(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
}

/// The outputs as result sets, one per output directory (one set when, as usual, the three
/// outputs share a directory): each set replaces the previous one whole or not at all.
class Outputs {
 public:
  std::string stage(const std::string& path) {
    const std::filesystem::path p(path);
    auto& set = sets_[p.parent_path().string()];
    if (!set) set = std::make_unique<rea::io::OutputSet>(p.parent_path().string());
    return set->add(p.filename().string());
  }
  void commit() {
    for (auto& [dir, set] : sets_) set->commit();
  }

 private:
  std::map<std::string, std::unique_ptr<rea::io::OutputSet>> sets_;
};

void writeText(const std::string& path, const std::string& text) {
  ensureParent(path);
  rea::io::AtomicFile file(path);
  std::fputs(text.c_str(), file.stream());
  file.commit();
}

/// The summary sits beside the report: its name without the extension, then "_summary.json".
std::string summaryPath(const std::string& report) {
  std::filesystem::path p(report);
  return (p.parent_path() /
          (p.stem().string() + rea::elim::stepOutputName(rea::elim::scaleOutputFiles(), "summary", "")))
      .string();
}

/// role → the file's path as seen from the summary's folder.
rea::elim::StepFiles scaleFiles(const rea::prep::ScaleConfig& c, const std::string& summary) {
  const std::filesystem::path from = std::filesystem::absolute(summary).parent_path();
  const auto rel = [&](const std::string& p) {
    return std::filesystem::absolute(p).lexically_normal().lexically_relative(from).string();
  };
  return {{"summary", rel(summary)},
          {"model", rel(c.output_urdf)},
          {"markers", rel(c.output_markers)},
          {"report", rel(c.output_report)}};
}

int run(const rea::cli::Args& args) {
  namespace prep = rea::prep;
  // Every input error (config, files, model, implausible dimensions) reaches runMain, which
  // prints it as "rea_scale: error: ..." and exits 2.
  const prep::ScaleConfig config = prep::loadScaleConfig(args.required("config"));
  if (args.has("print-config")) {
    std::cout << prep::printScaleConfig(config);
    return 0;
  }
  const prep::ScaleResult result = prep::calibrate(config);
  const std::string report = prep::formatReport(config, result);
  Outputs out;
  writeText(out.stage(config.output_urdf), result.urdf);
  rea::model::saveMarkerSet(result.markers, out.stage(config.output_markers),
                            "calibrated by rea_scale from " + prep::calibrationTrial(config));
  writeText(out.stage(config.output_report), report);
  const std::string summary = summaryPath(config.output_report);
  writeText(out.stage(summary), rea::elim::formatScaleSummaryJson(config, result, scaleFiles(config, summary),
                                                                  rea::cli::versionLine("rea_scale")));
  out.commit();
  std::cout << report;
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return rea::cli::runMain(argc, argv, kUsage, {"config", "print-config"}, run); }
