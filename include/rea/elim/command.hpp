// The body of rea_calibrate and rea_track: read the run config, run the REA, print progress
// and the summary, write the result set. Exit status 0 on success, 1 when the loop diverges
// or the solver fails (nothing written), 2 on input errors (thrown to cli::runMain).
#pragma once

#include "rea/cli/args.hpp"

namespace rea::elim {

/// `calibrate`: write the calibrated model, its marker set and the parameter table too.
int runCommand(const cli::Args& args, bool calibrate);

}  // namespace rea::elim
