// Trial: one dynamic trial, conditioned and cut to the analysed window.
//
// Config schema (the `trial:` node of a run config; relative paths are relative to the file):
//
//   trial:
//     markers: walk.trc | walk.c3d          # required
//     forces:                               # optional; either
//       mot: walk_grf.mot                   #   an OpenSim .mot/.sto
//       external_loads: walk_grf.xml        #   and its ExternalLoads XML (body mapping)
//     # or forces: {mot: grf.mot, loads: {R_: calcn_r, L_: calcn_l}}
//     #   (no ExternalLoads file: column prefix -> body, each prefix P reading
//     #   P ground_force_v{x,y,z}, P ground_force_p{x,y,z} and, if present, P ground_torque_{x,y,z},
//     #   in ground; prefix "" is the unprefixed group, e.g. {"": calcn_r, "1_": calcn_l})
//     # or forces: {mot: grf.mot, loads: auto}
//     #   (every such column group is a plate; each contact goes to the foot over its COP)
//     # or forces: {c3d: walk.c3d, c3d_plates: {1: calcn_r, 2: calcn_l}}
//     #   (plate number, 1-based -> body; c3d defaults to the markers file)
//     # or forces: {c3d_plates: auto, feet: {calcn_r: [RHEE, RTOE], calcn_l: [LHEE, LTOE]}}
//     #   (each contact of each plate goes to the foot whose markers are over its COP)
//     #   feet: body -> its markers, with any of the forms: for the auto plates and for stance
//     #   detection (trial_stances.hpp). Absent: the marker set's foot markers when the command
//     #   has a marker set (rea_ik passes them to loadTrial); auto plates need one or the other.
//     #   any of them with free_moments: none: each load's free moment (torque) set to zero, the
//     #   force at the centre of pressure only (default: measured)
//     lab_frame: {up: Y, forward: X}        # default; signed axes, e.g. {up: Z, forward: -Y}
//     filter: {markers_hz: 6, forces_hz: 6, order: 4}  # 0/absent = no filtering; order is
//                                           # the zero-lag order (even), see prep/filter.hpp
//     cop_threshold_n: 20                   # vertical force below this = unloaded (default 20);
//                                           # the COP of an unloaded sample is never read
//     events: {min_contact_s: 0.05, min_gap_s: 0.02}   # optional, defaults shown
//     window: {start: 0.618, end: 1.853}    # explicit, s
//     # or window: {gait_cycle: right | left | first | <body>, require_force_data: true}
//     # or window: {gait_cycle: right, events: c3d}: the cycle between two "Foot Strike" events
//     #   of that side (EVENT:CONTEXTS Right/Left) in the C3D markers file; no plates needed
//     # or window: auto, the same as {auto: cycle, gait_cycle: any}: the longest gait cycle
//     #   (heel strike to the next heel strike of the same foot, from the marker stances; right,
//     #   left, any or a body) in which every stance of every foot is measured by a load (the
//     #   plate's heel strike where a plate measures it); where no cycle is, the one whose
//     #   unmeasured stance is the least share of it (at most 35 %), warned: the REA estimates
//     #   that load (rea.unmeasured_stance)
//     # or window: {auto: span}: the longest span between two gait events (heel strikes and
//     #   toe-offs of any foot, or the ends of the data) in which every stance is measured
//     #   (auto needs the feet's markers; none qualifying: an io::InputError naming the key and
//     #   listing each candidate with its unmeasured stance)
//     # absent: the whole overlap of marker and force data
//     resample_forces: markers              # optional: loads onto the marker frames (after
//                                           # filtering; default: keep the force rate)
//
// Order of work: read -> plausibility of the loads (COP only where loaded) -> drop markers
// missing throughout (warning) -> check that marker and force times overlap -> rotate lab to
// model frame (X forward, Y up, Z right) -> auto plates to feet -> loaded flags and gait events
// from the unfiltered vertical force -> stances of the feet from the unfiltered markers of the
// whole trial, measured against the loaded flags -> filter markers, forces, torques, COP (COP
// only while loaded) -> mask unloaded samples (force/torque 0, COP held) -> select the window
// -> crop -> report marker gaps inside the window. Filtering happens before cropping so the
// window's ends are not filter transients.
//
// Errors: config problems throw config::ConfigError ("run.yaml:12: trial.filter.markers_hz:
// ..."), data problems io::InputError naming the file; repairs are described in *warnings.
#pragma once

#include "rea/config/config.hpp"
#include "rea/io/c3d.hpp"
#include "rea/io/error.hpp"
#include "rea/io/external_loads.hpp"
#include "rea/io/marker_table.hpp"
#include "rea/io/plausibility.hpp"
#include "rea/trial/events.hpp"
#include "rea/trial/loads.hpp"
#include "rea/trial/trial_stances.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace rea::config {
template <class C>
class Schema;
}

namespace rea::prep {

/// Settings of a trial, as parsed from config (each `*Where` is the config location used in
/// messages about that setting).
struct TrialSettings {
  std::string markersFile, forcesFile;       ///< for messages
  std::string forcesWhere = "trial.forces";  ///< config location of the force-plate bodies
  /// forces.feet: body -> its markers, to find the foot over each auto contact and the stances.
  FootMarkers autoFeet;
  /// The command's marker set's feet (loadTrial's argument): used when forces.feet is absent.
  FootMarkers markerSetFeet;
  Eigen::Matrix3d labToModel = Eigen::Matrix3d::Identity();
  std::string labUp = "Y", labForward = "X";  ///< lab_frame as given (labToModel from them)
  int filterOrder = 4;
  double markersHz = 0, forcesHz = 0;  ///< 0: no filtering
  std::string markersHzWhere = "filter.markers_hz", forcesHzWhere = "filter.forces_hz";
  double copThreshold = 20;
  EventOptions events;
  enum class WindowKind { Whole, Explicit, GaitCycle, Auto } windowKind = WindowKind::Whole;
  bool autoSpan = false;  ///< window auto: span (else cycle, of gaitFoot: right, left, any, body)
  /// auto: span's longest span, s: single shooting drifts with the window's square (a 3 s
  /// window of the treadmill trial diverged where its 1.2 s cycles converged)
  double spanMaxS = 2.5;
  double windowStart = 0, windowEnd = 0;
  std::string gaitFoot = "first";
  bool requireForceData = true;
  std::string windowWhere = "window";
  bool labEvents = false;  ///< gait cycle from the C3D file's EVENT group (window.events: c3d)
  bool resampleForcesToMarkers = false;
  bool freeMoments = true;        ///< forces.free_moments: measured (default) | none
  io::PlausibleRanges plausible;  ///< plausibility: beyond it markers are masked, loads refused
};

struct Trial {
  io::MarkerTable markers;  ///< model frame, filtered, cropped to the window
  /// The same frames and markers as `markers`, unfiltered (as in the file, model frame): what
  /// IK errors are reported against (OpenSim reports against the file's markers).
  io::MarkerTable rawMarkers;
  io::GroundReactions loads;       ///< model frame, filtered, masked (no NaN), cropped
  LoadedFlags loaded;              ///< per load and sample of loads.times
  std::vector<FootEvents> events;  ///< over the whole trial
  /// Over the whole trial, from the feet's unfiltered markers, measured against the loads (empty
  /// when no feet were known at loading: see TrialSettings::autoFeet, markerSetFeet).
  std::vector<Stance> stances;
  bool stancesOfWholeTrial = false;         ///< stances were detected (feet known) before cropping
  double markersStart = 0, markersEnd = 0;  ///< s: the marker data before cropping
  std::vector<io::C3dEvent> labEvents;      ///< the C3D EVENT group, when the window uses it
  Window window;
  TrialSettings settings;
  bool hasForces() const { return !loads.forces.empty(); }
};

/// The `trial:` section's `forces:`, as parsed (paths resolved against the config's folder;
/// nothing read yet). Each `*Where` is the config location that messages about it name.
struct ForcesSpec {
  enum class Source { None, MotExternalLoads, MotLoads, C3dPlates } source = Source::None;
  std::string mot, externalLoads;
  std::string c3d;                                          ///< forces.c3d; empty with c3d_plates: the markers file
  bool autoGroups = false;                                  ///< loads: auto
  std::vector<std::pair<std::string, std::string>> groups;  ///< loads: {prefix: body}
  bool autoPlates = false;                                  ///< c3d_plates: auto
  std::vector<std::pair<int, std::string>> plates;          ///< c3d_plates: {n: body}
  std::string where, loadsWhere, platesWhere;
};

/// A `trial:` section read once, at the command's door: its files and every setting. The
/// trial is then loaded from this alone (the run sees no YAML).
struct TrialSpec {
  std::string markers, markersWhere;
  ForcesSpec forces;
  TrialSettings settings;
  std::string where;        ///< the `trial:` section
  std::string windowWhere;  ///< its `window:` (or where one would go)
  std::string eventsWhere;  ///< window.events, when the window uses the C3D events
};

/// Parses a whole `trial:` node (every key checked; no file read), by trialSchema().
TrialSpec parseTrialSpec(const config::ConfigNode& trial_node);
/// The `trial:` section's schema (src/trial/trial_schema.cpp), its effective config as YAML and
/// its reference table (docs/config.md).
const config::Schema<TrialSpec>& trialSchema();
std::string printTrialSpec(const TrialSpec& spec);
std::string trialConfigMarkdown();

/// Reads and conditions the trial `spec` describes, with the command's marker set's feet
/// (footMarkers in trial_checks.hpp) for auto plates and stance detection when the config names
/// no forces.feet.
Trial loadTrial(const TrialSpec& spec, const FootMarkers& marker_set_feet, io::Warnings* warnings = nullptr);
/// The files `spec` reads, as (role, path): markers, then forces.mot and forces.external_loads,
/// or forces.c3d.
std::vector<std::pair<std::string, std::string>> trialFiles(const TrialSpec& spec);

/// Reads and conditions the trial the `trial:` config node describes.
Trial loadTrial(const config::ConfigNode& trial_node, io::Warnings* warnings = nullptr);
/// The same with the command's marker set's feet (footMarkers in trial_checks.hpp), for auto
/// plates and stance detection when the config names no forces.feet.
Trial loadTrial(const config::ConfigNode& trial_node, const FootMarkers& marker_set_feet,
                io::Warnings* warnings = nullptr);

/// The files a `trial:` node reads, as (role, resolved path): markers, then forces.mot and
/// forces.external_loads, or forces.c3d (for provenance; the node is not otherwise checked).
std::vector<std::pair<std::string, std::string>> trialFiles(const config::ConfigNode& trial_node);

/// Parses the settings part of a `trial:` node (not the file paths).
TrialSettings parseTrialSettings(const config::ConfigNode& trial_node);

/// Conditions already-read data (lab frame) by `settings`; `loads` may have no forces.
Trial conditionTrial(io::MarkerTable markers, io::GroundReactions loads, const TrialSettings& settings,
                     io::Warnings* warnings = nullptr, const std::vector<io::C3dEvent>& lab_events = {});

/// The first `foot` (right, left, first) gait cycle between two foot-strike events ("Foot
/// Strike" or "Heel Strike" labels, context Right/Left) inside [start, end]; io::InputError
/// listing the events found otherwise.
Window cycleFromLabEvents(const std::vector<io::C3dEvent>& events, const std::string& foot, double start, double end);

/// window: auto. `foot` (cycle): right, left, any or a body; [start, end]: where both marker and
/// force data are.
struct AutoWindowRequest {
  bool span = false;
  std::string foot = "any";
  double start = 0, end = 0;
  double max_span_s = 2.5;  ///< span: the longest accepted
};

/// The window `request` asks for among `stances` (measured) and the plates' `events` (heel
/// strikes and toe-offs of measured stances snap to the plate's); io::InputError listing the
/// candidates and the unmeasured stance of each when none qualifies.
Window autoWindow(const std::vector<Stance>& stances, const std::vector<FootEvents>& events,
                  const AutoWindowRequest& request);

/// Ground reactions from C3D force plates: plate (1-based) -> body; times of the analog
/// samples from the first point frame. Throws io::InputError for a plate the file lacks.
io::GroundReactions groundReactionsFromC3d(const std::string& c3d_path,
                                           const std::vector<std::pair<int, std::string>>& plates,
                                           io::Warnings* warnings = nullptr);

}  // namespace rea::prep
