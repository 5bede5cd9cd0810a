// OpenSim out: a Model with any Parameters and a marker set as an OpenSim 4.x .osim model, so
// that OpenSim's own tools (inverse dynamics, analyses) can run on rea's models and results.
#pragma once

#include <string>
#include <vector>

#include "rea/model/marker_set.hpp"
#include "rea/model/model.hpp"

namespace rea::model {

/// rea's gravity: model frame Y up, standard gravity (rea::ClosedLoopOptions' default).
inline Vec3<double> kOsimGravity() { return Vec3<double>(0.0, -9.80665, 0.0); }

/// .osim text of `model` with the numbers of `params`. Each body is the link its joint moves
/// (mass, centre of mass and inertia about it in the body frame, massless ones included); each
/// movable joint a PinJoint (revolute: OpenSim's Z turned onto the URDF axis by the offset
/// frames) or SliderJoint (prismatic: X onto the axis), whose one coordinate carries the URDF
/// joint's name and limits; every link merged into a body is a massless body on a WeldJoint at
/// its pose, so markers keep their URDF link. Couplings become CoordinateCouplerConstraints
/// (q_dep = multiplier q_ind + offset). Markers of `markers` on their links' frames.
/// Each body with mass carries its display shape (displayEllipsoid) on a frame at its centre of
/// mass, so OpenSim's GUI shows a body, not bare frames.
/// Throws ModelError when params does not fit the model, a marker names a link the model lacks,
/// two bodies or joints would share a name, or a body, joint or marker name holds a character
/// OpenSim's component paths refuse ('\\', '/', '*', '+', space, a control byte).
std::string toOsim(const Model& model, const Parameters<double>& params, const MarkerSet& markers,
                   const std::string& comment = "", const Vec3<double>& gravity = kOsimGravity());

/// The solid ellipsoid with a body's mass and central inertia: `radii` (m, at least 5 mm) along
/// the columns of `axes` (its principal axes in the body frame, a rotation).
struct DisplayEllipsoid {
  Vec3<double> radii;
  Mat3<double> axes;
};
DisplayEllipsoid displayEllipsoid(const BodyInertia<double>& body);

/// Throws ModelError naming the first body, joint or marker whose name OpenSim's component
/// paths refuse (what toOsim checks), so a run can refuse it before it solves.
void checkOsimNames(const Model& model, const MarkerSet& markers);

/// Writes toOsim(...) to `path` atomically (rea/io/atomic_file.hpp): whole or not at all.
void saveOsim(const Model& model, const Parameters<double>& params, const MarkerSet& markers, const std::string& path,
              const std::string& comment = "");

/// One ExternalForce of an OpenSim ExternalLoads file: force and point in the ground frame,
/// columns <prefix>force_v{x,y,z}, <prefix>point_p{x,y,z}, <prefix>torque_{x,y,z}.
struct OsimExternalForce {
  std::string name;  ///< the force's name (and column prefix without the trailing '_')
  std::string link;  ///< the URDF link it acts on
};

/// ExternalLoads XML naming `data_file` (a .sto beside it) with one ExternalForce per entry,
/// each applied to its link's OpenSim body. Throws ModelError for a link the model lacks.
std::string toOsimExternalLoads(const Model& model, const std::vector<OsimExternalForce>& forces,
                                const std::string& data_file);

/// Writes text atomically (for the ExternalLoads XML).
void saveText(const std::string& text, const std::string& path);

}  // namespace rea::model
