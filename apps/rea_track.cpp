// rea_track: the REA on any trial with a (calibrated) model: Mods 1-3, the parameters fixed.
// Config: rea/elim/run.hpp; outputs: rea/elim/results.hpp.
#include "rea/cli/args.hpp"
#include "rea/elim/command.hpp"

namespace {

const char* kUsage =
    "usage: rea_track --config FILE.yaml [--out DIR] [--max-iterations N] [--mods 123]\n"
    "  Runs the residual elimination algorithm on the trial of the config's `trial:` section\n"
    "  with the model of its `rea:` section; --mods picks the modifications (any of 1 marker\n"
    "  weights, 2 tracked curves, 3 gains; 0 or none = the original REA) over\n"
    "  the config's rea.mods. Writes summary.json, .mot, .trc, .sto, errors and a report into rea.output.dir.\n\n"
    "  --print-config prints the effective rea: and trial: sections and exits; --config-docs their reference.";

}  // namespace

int main(int argc, char** argv) {
  return rea::cli::runMain(argc, argv, kUsage,
                           {"config", "mods", "out", "max-iterations", "print-config", "config-docs"},
                           [](const rea::cli::Args& a) { return rea::elim::runCommand(a, false); });
}
