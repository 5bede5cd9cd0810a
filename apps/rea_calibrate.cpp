// rea_calibrate: the enhanced REA on a calibration trial, calibrating the model's joint and
// inertial parameters (Mod 4) with Mods 1-3. Config: rea/elim/run.hpp; outputs: rea/elim/results.hpp.
#include "rea/cli/args.hpp"
#include "rea/elim/command.hpp"

namespace {

const char* kUsage =
    "usage: rea_calibrate --config FILE.yaml [--out DIR] [--max-iterations N] [--mods 1234]\n"
    "  Runs the residual elimination algorithm on the trial of the config's `trial:` section\n"
    "  (or on every trial of `trials:`, calibrating one model on all of them together) with the\n"
    "  model of its `rea:` section; --mods picks the modifications (any of 1 marker weights,\n"
    "  2 tracked curves, 3 gains, 4 model parameters; 0 or none = the original REA) over the\n"
    "  config's rea.mods. Writes summary.json, .mot, .trc, .sto, errors and a report, and the\n"
    "  calibrated URDF, its marker set and the parameter table, into rea.output.dir.\n"
    "  --print-config prints the effective rea: and trial: sections (defaults filled) and exits;\n"
    "  --config-docs prints the reference of every rea:, ik: and trial: key (docs/config.md).\n";

}  // namespace

int main(int argc, char** argv) {
  return rea::cli::runMain(argc, argv, kUsage,
                           {"config", "mods", "out", "max-iterations", "print-config", "config-docs"},
                           [](const rea::cli::Args& a) { return rea::elim::runCommand(a, true); });
}
