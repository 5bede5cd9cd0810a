// Ground-reaction conditioning: which samples are loaded, COP masking, resampling.
//
// Downstream code forms moments p x f for every load at every time, so after maskUnloaded no
// load holds NaN: an unloaded foot has zero force and torque and a finite, held COP.
#pragma once

#include "rea/io/error.hpp"
#include "rea/io/external_loads.hpp"

#include <Eigen/Core>

#include <vector>

namespace rea::prep {

using io::Warnings;

/// loaded[i][s]: load i carries weight at sample s.
using LoadedFlags = std::vector<std::vector<bool>>;

/// True where the force component along `up_axis` (0 X, 1 Y, 2 Z; model frame: 1) exceeds
/// threshold_n. Negative vertical forces (plate noise, down to -8.5 N in the running trial)
/// and NaN are unloaded.
LoadedFlags loadedSamples(const io::GroundReactions& loads, double threshold_n, int up_axis = 1);

/// A free moment at the centre of pressure acts about the vertical alone; torque columns whose
/// horizontal components equal those of p × f (to 10 % RMS over the loaded samples, and above
/// 2 N m RMS) hold the moment about the lab origin instead, as some plate software exports it.
/// Those loads get torque − p × f, with a warning naming the file, the load and the match; a
/// load whose horizontal torque is large and unlike p × f is warned as such, unchanged. Loads in
/// the model frame (Y up); call before maskUnloaded.
void freeMomentsAtCop(io::GroundReactions& loads, const LoadedFlags& loaded, const std::string& file,
                      Warnings* warnings = nullptr);

/// Sets force and torque to zero where unloaded, and the COP to the last loaded COP (before
/// the first contact: the first loaded COP). A NaN COP at a loaded sample (e.g. a C3D plate
/// below its own threshold) is held the same way. A load never loaded gets COP 0 and a warning.
void maskUnloaded(io::GroundReactions& loads, const LoadedFlags& loaded, Warnings* warnings = nullptr);

/// Linear interpolation of every load onto `times` (which must lie inside the data: error
/// otherwise, with 1e-4 s of slack for rounded time columns). Anti-aliasing: if `times` is
/// coarser than the data and the data were not low-passed below the new Nyquist frequency
/// (filtered_below_hz <= 0 or >= it), a copy is first low-passed at 0.5 x the new Nyquist
/// (8th-order zero lag) and a warning says so. Throws io::InputError.
io::GroundReactions resampleGroundReactions(const io::GroundReactions& loads, const Eigen::VectorXd& times,
                                            double filtered_below_hz, Warnings* warnings = nullptr);

/// Loaded flags on a new grid: at a source sample its flag, between samples loaded if either
/// neighbour is (the interpolated force is non-zero there).
LoadedFlags resampleLoaded(const LoadedFlags& loaded, const Eigen::VectorXd& from, const Eigen::VectorXd& to);

/// Linear interpolation of the columns of `values` (3 x from.size()) at `to` (inside `from`).
Eigen::Matrix3Xd interpolateColumns(const Eigen::VectorXd& from, const Eigen::Matrix3Xd& values,
                                    const Eigen::VectorXd& to);

}  // namespace rea::prep
