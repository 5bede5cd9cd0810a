// What OpenSim's tools need beside an REA result: the calibrated model as .osim, the REA's
// exact motion (q, u, u̇ at every frame) and an ExternalLoads file for the applied loads.
#pragma once

#include <string>

#include "rea/io/storage.hpp"
#include "rea/elim/run.hpp"

namespace rea::elim {

/// The REA's motion at every frame in full (coupled) coordinates, radians and metres: columns
/// /jointset/J/C/value, /speed and /acceleration per coordinate C of joint J (rea_model names
/// both after the URDF joint). From the rollout and the closed loop's accelerations, not
/// differentiated samples, so inverse dynamics on it reproduces the REA's residuals.
io::Storage reaStates(const RunResult& r);

/// OpenSim ExternalLoads XML for `grf_file` (the result's <name>_grf.sto, whose columns are
/// <load>_force_v*, <load>_point_p*, <load>_torque_* in ground): one ExternalForce per load,
/// on its body. Throws io::InputError when the storage lacks a load's columns.
std::string reaExternalLoadsXml(const RunResult& r, const std::string& grf_file);

}  // namespace rea::elim
