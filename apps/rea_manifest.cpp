// rea_manifest: the YAML side of scripts/rea-batch.sh — reads a batch manifest, writes every
// step's run config and the plan the script runs, and writes batch.json from the script's
// status files. Library: rea/batch/manifest.hpp.
#include <iostream>

#include "rea/batch/manifest.hpp"
#include "rea/cli/args.hpp"
#include "rea/io/atomic_file.hpp"

namespace {

const char* kUsage =
    "usage: rea_manifest --plan MANIFEST.yaml\n"
    "       rea_manifest --where MANIFEST.yaml\n"
    "       rea_manifest --status MANIFEST.yaml --started TIME --finished TIME\n"
    "  --plan checks the manifest, writes each step's run config under its output_dir\n"
    "  (<subject>/configs/) and <output_dir>/.batch/plan.tsv, and prints output_dir.\n"
    "  --where checks the manifest and prints output_dir, writing nothing (for the Slurm jobs,\n"
    "  which run the plan their submission wrote).\n"
    "  --status writes <output_dir>/batch.json from the plan and the steps' status files\n"
    "  (.batch/status/<step>.tsv, written by scripts/rea-batch.sh).\n";

int run(const rea::cli::Args& args) {
  if (int(args.has("plan")) + int(args.has("status")) + int(args.has("where")) != 1)
    throw rea::cli::ArgError("expected exactly one of --plan, --where and --status");
  if (args.has("where")) {
    std::cout << rea::batch::planBatch(args.required("where")).output_dir << "\n";
    return 0;
  }
  if (args.has("plan")) {
    const rea::batch::Plan plan = rea::batch::planBatch(args.required("plan"));
    rea::batch::writePlan(plan);
    std::cout << plan.output_dir << "\n";
    return 0;
  }
  const rea::batch::Plan plan = rea::batch::planBatch(args.required("status"));
  rea::io::AtomicFile out(plan.output_dir + "/batch.json");
  std::fputs(rea::batch::batchJson(plan, args.required("started"), args.required("finished")).c_str(), out.stream());
  out.commit();
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return rea::cli::runMain(argc, argv, kUsage, {"plan", "where", "status", "started", "finished"}, run);
}
