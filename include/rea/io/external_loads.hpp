// OpenSim ExternalLoads XML and the ground reactions it maps onto bodies.
//
// An ExternalLoads file lists ExternalForce objects; each names the body the load acts on
// (applied_to_body), the frames force and point are expressed in, and column-name prefixes in
// the data file: force_identifier "ground_force_v" selects columns ground_force_vx/vy/vz,
// point_identifier "ground_force_p" selects ground_force_px/py/pz, torque_identifier
// "ground_torque_" selects ground_torque_x/y/z. The OpenSim example trials use this naming with
// a "1_" prefix for the second foot (calcn_l).
#pragma once

#include "rea/io/error.hpp"
#include "rea/io/storage.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace rea::io {

struct ExternalForceSpec {
  std::string name;           ///< ExternalForce name attribute
  std::string appliedToBody;  ///< e.g. calcn_r
  std::string forceExpressedInBody = "ground";
  std::string pointExpressedInBody = "ground";
  std::string forceIdentifier;   ///< column prefix, e.g. ground_force_v
  std::string pointIdentifier;   ///< column prefix, e.g. ground_force_p (may be empty)
  std::string torqueIdentifier;  ///< column prefix, e.g. ground_torque_ (may be empty)
  std::string dataSourceName;    ///< per-force data source ("Unassigned" if none)
  bool disabled = false;         ///< isDisabled / appliesForce=false
};

struct ExternalLoads {
  std::string name;
  std::vector<ExternalForceSpec> forces;
  std::string datafile;  ///< the <datafile> element (may be empty)
};

/// Parses an ExternalLoads XML file. Throws InputError (file:line: ...) for malformed XML, a
/// missing <ExternalLoads> element, or an ExternalForce without applied_to_body or
/// force_identifier.
ExternalLoads readExternalLoads(const std::string& path);

/// One applied load sampled at GroundReactions::times, all in the lab (ground) frame:
/// force in N, point (centre of pressure) in m, torque (free moment) in N m.
struct AppliedForce {
  std::string name;         ///< ExternalForce name, or force-plate name
  std::string body;         ///< body the load acts on
  Eigen::Matrix3Xd force;   ///< 3 x samples
  Eigen::Matrix3Xd point;   ///< 3 x samples; meaningless (often stale) while the force is ~0
  Eigen::Matrix3Xd torque;  ///< 3 x samples; zero if the file has no torque columns
};

/// Ground reaction loads per body, as a tracking or inverse-dynamics step consumes them.
struct GroundReactions {
  Eigen::VectorXd times;  ///< seconds
  std::vector<AppliedForce> forces;

  int numSamples() const { return static_cast<int>(times.size()); }
  /// The load applied to a body; throws InputError if no load names that body.
  const AppliedForce& onBody(const std::string& body) const;
  /// Sum of all forces (3 x samples).
  Eigen::Matrix3Xd totalForce() const;
};

/// Maps the columns of a storage to the ExternalForces of `loads`. Only forces expressed in
/// ground are supported (others throw: transforming needs the model's kinematics). A column an
/// ExternalForce names but the storage lacks throws InputError listing the missing labels.
/// `source` names the storage in messages. Disabled forces are skipped.
GroundReactions groundReactionsFrom(const ExternalLoads& loads, const Storage& storage,
                                    const std::string& source = "storage");

/// The column-name prefixes of `storage` that form a ground-reaction group without an
/// ExternalLoads file: prefix P (may be empty) with all of P ground_force_v{x,y,z} and
/// P ground_force_p{x,y,z}; in the order of their first column.
std::vector<std::string> groundReactionPrefixes(const Storage& storage);

/// Ground reactions read by column names alone, what an ExternalLoads file would say for them:
/// each (prefix, body) reads <prefix>ground_force_v*, <prefix>ground_force_p* and, when the file
/// has any <prefix>ground_torque_* column, <prefix>ground_torque_{x,y,z} (else zero torque), all
/// in ground. The load is named <prefix>ground_force. Throws InputError naming `source`, the
/// prefix and the groups the file does have when a prefix's columns are missing.
GroundReactions groundReactionsFromPrefixes(const Storage& storage,
                                            const std::vector<std::pair<std::string, std::string>>& prefix_body,
                                            const std::string& source);

/// Reads the ExternalLoads XML and the .mot/.sto it refers to (mot_path; pass the data file
/// explicitly, the XML's datafile is often a bare or stale name) and maps columns to bodies.
GroundReactions loadGroundReactions(const std::string& external_loads_xml, const std::string& mot_path,
                                    Warnings* warnings = nullptr);

}  // namespace rea::io
