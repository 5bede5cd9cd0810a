// rea_compare_mot: compares two OpenSim storages (.mot/.sto) column by column over their common
// times and prints the RMS, maximum and mean difference per coordinate (degrees for rotational
// coordinates, mm for translations). The demo uses it to show how well rea_ik recovers the
// synthetic subject's true coordinates.
#include <cstdio>
#include <iostream>
#include <string>

#include "rea/cli/args.hpp"
#include "rea/io/error.hpp"
#include "rea/io/storage.hpp"
#include "rea/model/urdf_loader.hpp"
#include "rea/synth/synthetic.hpp"

namespace {

constexpr int kBadInput = 2;

const char* kUsage =
    "usage: rea_compare_mot --truth FILE.mot --estimate FILE.mot [--urdf FILE]\n"
    "  Prints, per coordinate both files hold, the RMS / max / mean of estimate - truth over the\n"
    "  estimate's times inside the truth's range (truth interpolated linearly): degrees for\n"
    "  rotational coordinates, mm for translations. Translations are the model's prismatic\n"
    "  joints with --urdf, otherwise the columns named *_tx, *_ty, *_tz.\n";

int run(const rea::cli::Args& args) {
  const std::string truth_path = args.required("truth"), estimate_path = args.required("estimate");
  try {
    std::vector<std::string> translational;
    if (args.has("urdf")) {
      const rea::model::Model model = rea::model::loadUrdfFile(args.required("urdf"));
      for (const auto& j : model.joints)
        if (j.type == rea::model::JointType::Prismatic) translational.push_back(j.name);
      if (translational.empty()) translational.push_back("");  // none: every column rotational
    }
    rea::io::Warnings warnings;
    const rea::io::Storage truth = rea::io::readStorage(truth_path, &warnings);
    const rea::io::Storage estimate = rea::io::readStorage(estimate_path, &warnings);
    for (const auto& w : warnings) std::cerr << "rea_compare_mot: warning: " << w << "\n";
    const auto diffs = rea::prep::compareStorages(truth, estimate, translational);
    std::printf("%s against %s (%d common coordinates):\n", estimate_path.c_str(), truth_path.c_str(),
                int(diffs.size()));
    std::fputs(rea::prep::formatDifferences(diffs).c_str(), stdout);
  } catch (const rea::io::InputError& e) {
    std::cerr << "rea_compare_mot: " << e.what() << "\n";
    return kBadInput;
  } catch (const rea::model::ModelError& e) {
    std::cerr << "rea_compare_mot: " << e.what() << "\n";
    return kBadInput;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return rea::cli::runMain(argc, argv, kUsage, {"truth", "estimate", "urdf"}, run); }
