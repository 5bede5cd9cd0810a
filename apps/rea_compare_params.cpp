// rea_compare_params: rea_calibrate's parameter table against the synthetic subject's truth.
#include <iostream>

#include "rea/cli/args.hpp"
#include "rea/elim/truth.hpp"

namespace {

const char* kUsage =
    "usage: rea_compare_params --truth truth_parameters.csv --calibrated NAME_parameters.csv\n"
    "  Per Mod-4 group: RMS error of the starting and the calibrated parameters against the\n"
    "  truth rea_synth --rea wrote, and the share of the starting error removed.\n";

}  // namespace

int main(int argc, char** argv) {
  return rea::cli::runMain(argc, argv, kUsage, {"truth", "calibrated"}, [](const rea::cli::Args& a) {
    std::cout << rea::elim::compareWithTruth(a.required("truth"), a.required("calibrated"));
    return 0;
  });
}
