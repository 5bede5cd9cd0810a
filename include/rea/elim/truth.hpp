// Calibrated parameters against a known truth (the synthetic subject): per Mod-4 group, how far
// the starting model and the calibrated one are from the true parameters.
#pragma once

#include <string>

namespace rea::elim {

/// Reads rea_synth's truth_parameters.csv (kind,name,parameter,nominal,true) and
/// rea_calibrate's <name>_parameters.csv (variable,group,initial,calibrated,...) and formats,
/// per group, the RMS error of the initial and calibrated values against the truth and the
/// share of the initial error removed. Throws io::InputError naming the file and line.
std::string compareWithTruth(const std::string& truth_csv, const std::string& parameters_csv);

}  // namespace rea::elim
