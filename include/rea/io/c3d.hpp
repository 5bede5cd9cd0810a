// C3D motion-capture files (https://www.c3d.org), read by our own code.
//
// Why our own reader: no C++ C3D library is packaged in Debian (`apt-cache search c3d` lists
// none; ezc3d and BTK would have to be vendored or built from source), and the subset gait
// needs -- header, parameter section, 3D points, analog channels and force platforms -- is a
// few hundred lines that rea_lib_io can own without new dependencies.
//
// Supported:
//  * processor types 84 (Intel: little-endian, IEEE floats), 85 (DEC: little-endian integers,
//    VAX F-floating floats) and 86 (MIPS / SGI: big-endian integers and IEEE floats);
//  * integer (POINT:SCALE > 0: int16 x scale) and floating-point (POINT:SCALE < 0) storage;
//  * the residual/camera word: negative means the point is missing (NaN in `points`);
//  * analog data scaled as (raw - ANALOG:OFFSET) * ANALOG:SCALE * ANALOG:GEN_SCALE, raw read as
//    signed or unsigned 16-bit per ANALOG:FORMAT (one value, or one per channel);
//  * POINT:LABELS / ANALOG:LABELS with their LABELS2, LABELS3, ... continuations;
//  * POINT:UNITS "mm", "cm" or "m" (converted to metres);
//  * FORCE_PLATFORM types 1-4, turned into force, centre of pressure and free moment in the lab
//    frame (see ForcePlateData for the conventions).
// Every inconsistency throws InputError naming the file, the byte offset or parameter, and what
// was expected.
#pragma once

#include "rea/io/error.hpp"
#include "rea/io/marker_table.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace rea::io {

/// One parameter of the parameter section. Numbers are converted to double whatever their
/// storage type; character data is split into strings along the first dimension.
struct C3dParameter {
  std::string group;
  std::string name;
  std::string description;
  int type = 0;                      ///< -1 char, 1 byte, 2 int16, 4 float
  std::vector<int> dims;             ///< as stored (first index fastest)
  std::vector<double> numbers;       ///< for numeric types, column-major as stored
  std::vector<std::string> strings;  ///< for char type (trailing blanks removed)
  bool locked = false;
  long byteOffset = 0;  ///< where the record starts in the file
};

struct C3dGroup {
  std::string name;
  std::string description;
  int id = 0;
  std::vector<C3dParameter> parameters;
};

/// Loads measured by one force platform, resampled to nothing: one sample per analog sample.
///
/// Conventions (C3D user guide): the plate axes come from FORCE_PLATFORM:CORNERS (lab
/// coordinates, corner 1 in the +x+y quadrant of the plate, then counter-clockwise about the
/// plate's z axis, which points down into the plate): x = c1 - c2, y from c1 - c4, z = x X y.
/// FORCE_PLATFORM:ORIGIN (types 2 and 4) is the geometric centre of the working surface relative
/// to the transducer origin, in plate axes (z is negative for a surface above the sensor). An
/// ORIGIN with z > 0 (the vector stored the other way round, as Qualisys writes it) is negated,
/// all three components, as ezc3d and Visual3D do, with a warning; `originFlipped` says so.
/// The channels are the load the plate exerts on the subject (Fz < 0 in plate axes while the
/// subject stands on a z-down plate), so `force` in the lab is R * F with no sign change.
///  type 1: Fx Fy Fz Px Py Tz, COP (Px, Py) relative to the surface centre, free moment Tz;
///  type 2: Fx Fy Fz Mx My Mz about the transducer origin;
///  type 3: Kistler fx12 fx34 fy14 fy23 fz1 fz2 fz3 fz4, ORIGIN = (a, b, az0): sensors at
///          (+-a, +-b), working surface at z = az0 (negative) from the sensor plane;
///  type 4: as type 2 after multiplying the 6 channels by FORCE_PLATFORM:CAL_MATRIX (6 x 6, row
///          index first in storage: element (r, c) is at flat index r + 6 c).
/// Moment channels in "Nmm" (ANALOG:UNITS) and lengths in POINT:UNITS are converted to N m / m.
/// The COP is NaN while |Fz| < copThreshold (no contact: the COP is undefined), and the free
/// moment is then zero.
struct ForcePlateData {
  int type = 0;
  std::vector<int> channels;                                   ///< 0-based analog channel indices
  Eigen::Matrix<double, 3, 4> corners;                         ///< lab coordinates, m
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();            ///< FORCE_PLATFORM:ORIGIN, m (z <= 0 for types 2, 4)
  bool originFlipped = false;                                  ///< ORIGIN was stored with z > 0 and negated
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();      ///< columns: plate axes in the lab
  Eigen::Vector3d transducerOrigin = Eigen::Vector3d::Zero();  ///< lab coordinates, m
  Eigen::Matrix<double, 6, 6> calMatrix = Eigen::Matrix<double, 6, 6>::Identity();  ///< type 4
  Eigen::Matrix3Xd force;        ///< N, lab frame, 3 x analog samples
  Eigen::Matrix3Xd cop;          ///< m, lab frame (on the working surface)
  Eigen::Matrix3Xd freeMoment;   ///< N m, lab frame (along the plate normal)
  Eigen::Matrix3Xd localForce;   ///< N, plate axes
  Eigen::Matrix3Xd localMoment;  ///< N m about the transducer origin, plate axes
};

/// One entry of the EVENT group (events a lab marked: "Foot Strike", "Foot Off", ...).
struct C3dEvent {
  std::string label;    ///< EVENT:LABELS, e.g. "Foot Strike"
  std::string context;  ///< EVENT:CONTEXTS, e.g. "Right", "Left", "General"
  std::string subject;  ///< EVENT:SUBJECTS (may be empty)
  double time = 0.0;    ///< s, 60 x minutes + seconds of EVENT:TIMES; same base as points.times
};

struct C3dFile {
  std::string path;
  int processorType = 84;   ///< 84 Intel, 85 DEC, 86 MIPS
  double pointScale = 0.0;  ///< header / POINT:SCALE (negative: float storage)
  int firstFrame = 1, lastFrame = 0;
  MarkerTable points;         ///< metres, NaN where residual < 0
  Eigen::MatrixXd residuals;  ///< points x frames: residual (in POINT:UNITS), -1 if missing
  std::vector<std::string> analogLabels;
  std::vector<std::string> analogUnits;
  std::vector<std::string> analogDescriptions;
  double analogRate = 0.0;  ///< Hz (0 if there are no analogs)
  int analogSamplesPerFrame = 0;
  Eigen::MatrixXd analogs;  ///< channels x samples, scaled to ANALOG:UNITS
  std::vector<C3dGroup> groups;
  std::vector<ForcePlateData> forcePlates;
  std::vector<C3dEvent> events;  ///< EVENT group, in file order

  bool floatStorage() const { return pointScale < 0; }
  int numFrames() const { return points.numFrames(); }
  /// Group by (case-insensitive) name, or nullptr.
  const C3dGroup* group(const std::string& name) const;
  /// Parameter by (case-insensitive) group and name, or nullptr.
  const C3dParameter* parameter(const std::string& group, const std::string& name) const;
  /// Analog channel index by label, or -1.
  int analogIndex(const std::string& label) const;
};

struct C3dReadOptions {
  double copThreshold = 10.0;  ///< N: |Fz| below this leaves the COP undefined (NaN)
  bool computeForcePlates = true;
};

/// Reads a C3D file. Repairs (e.g. POINT:USED disagreeing with the header) go to *warnings.
C3dFile readC3d(const std::string& path, Warnings* warnings = nullptr, const C3dReadOptions& options = {});

/// Decodes a 4-byte VAX F-floating number as stored in a DEC C3D file (bytes as in the file).
/// Exposed for tests.
double decodeVaxFloat(const unsigned char bytes[4]);

}  // namespace rea::io
