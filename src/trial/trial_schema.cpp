// The `trial:` section declared once (config/schema.hpp): parseTrialSpec, --print-config,
// docs/config.md and the batch's path keys come from this table. Its structured keys (forces,
// window, lab_frame) check their own shape; nothing here reads a file.
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "rea/io/format.hpp"
#include "rea/config/schema.hpp"
#include "rea/trial/frames.hpp"
#include "rea/trial/markers.hpp"
#include "rea/trial/trial.hpp"

namespace rea::prep {

namespace {

using io::formatNumber;

using config::ConfigNode;
using config::show;
using config::showPath;
using Ts = TrialSpec;
using WindowKind = TrialSettings::WindowKind;

void parseLabFrame(const ConfigNode& node, TrialSettings& s) {
  node.rejectUnknownKeys({"up", "forward"});
  const ConfigNode up = node["up"], forward = node["forward"];
  for (const ConfigNode& axis : {up, forward}) {
    try {
      axisVector(axis.string());
    } catch (const std::invalid_argument& e) {
      axis.fail(e.what());
    }
  }
  try {
    s.labToModel = labToModel(up.string(), forward.string());
  } catch (const std::invalid_argument& e) {
    node.fail(e.what());
  }
  s.labUp = up.string();
  s.labForward = forward.string();
}

// window: auto | {auto: cycle, gait_cycle: right|left|any|<body>} | {auto: span, max_s: s}.
void parseAutoWindow(const ConfigNode& node, TrialSettings& s) {
  s.windowKind = WindowKind::Auto;
  s.gaitFoot = "any";
  if (node.isScalar()) {
    if (node.string() != "auto")
      node.fail("expected auto, {auto: cycle | span}, {start, end} or {gait_cycle: right|left|first}, got '" +
                node.string() + "'");
    return;
  }
  node.rejectUnknownKeys({"auto", "gait_cycle", "max_s"});
  const std::string mode = node["auto"].string();
  if (mode != "cycle" && mode != "span") node["auto"].fail("expected cycle or span, got '" + mode + "'");
  s.autoSpan = mode == "span";
  if (node.has("gait_cycle")) {
    if (s.autoSpan) node["gait_cycle"].fail("gait_cycle goes with auto: cycle, not span");
    s.gaitFoot = node["gait_cycle"].string();
  }
  if (node.has("max_s")) {
    if (!s.autoSpan) node["max_s"].fail("max_s goes with auto: span, not cycle");
    s.spanMaxS = node["max_s"].number();
    if (!(s.spanMaxS > 0.0) || !std::isfinite(s.spanMaxS))
      node["max_s"].fail("expected a span length > 0 s, got " + node["max_s"].string());
  }
}

void parseWindow(const ConfigNode& node, TrialSettings& s) {
  s.windowWhere = node.where();
  if (node.isScalar() || node.has("auto")) return parseAutoWindow(node, s);
  node.rejectUnknownKeys({"start", "end", "gait_cycle", "require_force_data", "events", "auto"});
  const bool explicitWindow = node.has("start") || node.has("end");
  if (explicitWindow == node.has("gait_cycle"))
    node.fail("expected either {start, end} or {gait_cycle: right|left|first}");
  if (explicitWindow) {
    s.windowKind = WindowKind::Explicit;
    s.windowStart = node["start"].number();
    s.windowEnd = node["end"].number();
    if (!(s.windowEnd > s.windowStart))
      node["end"].fail("window end " + formatNumber(s.windowEnd) + " s must be after its start " +
                       formatNumber(s.windowStart) + " s");
    return;
  }
  s.windowKind = WindowKind::GaitCycle;
  s.gaitFoot = node["gait_cycle"].string();
  s.requireForceData = node.get("require_force_data", true);
  if (node.has("events")) {
    const std::string from = node["events"].string();
    if (from != "c3d" && from != "forces")
      node["events"].fail("expected 'c3d' (the C3D file's EVENT group) or 'forces' (from the plates), got '" + from +
                          "'");
    s.labEvents = from == "c3d";
    if (s.labEvents && s.gaitFoot != "right" && s.gaitFoot != "left" && s.gaitFoot != "first")
      node["gait_cycle"].fail("with events: c3d, expected right, left or first");
  }
}

std::string showWindow(const TrialSettings& s) {
  switch (s.windowKind) {
    case WindowKind::Whole:
      return "~";
    case WindowKind::Explicit:
      return "{start: " + show(s.windowStart) + ", end: " + show(s.windowEnd) + "}";
    case WindowKind::GaitCycle:
      return "{gait_cycle: " + s.gaitFoot + ", require_force_data: " + show(s.requireForceData) +
             (s.labEvents ? ", events: c3d}" : "}");
    case WindowKind::Auto:
      return s.autoSpan ? "{auto: span, max_s: " + show(s.spanMaxS) + "}"
                        : "{auto: cycle, gait_cycle: " + s.gaitFoot + "}";
  }
  return "~";
}

std::vector<std::pair<int, std::string>> parsePlates(const ConfigNode& node) {
  std::vector<std::pair<int, std::string>> plates;
  for (const auto& [key, body] : node.entries()) {
    char* end = nullptr;
    const long plate = std::strtol(key.c_str(), &end, 10);
    if (key.empty() || *end || plate < 1 || plate > 1000)
      body.fail("expected a force-plate number (1, 2, ...) as key, got '" + key + "'");
    plates.emplace_back(static_cast<int>(plate), body.string());
  }
  if (plates.empty()) node.fail("expected at least one plate: body entry");
  return plates;
}

void parseFeet(const ConfigNode& feet, TrialSettings& s) {
  for (const auto& [body, markers] : feet.entries()) s.autoFeet.emplace_back(body, markers.strings());
  if (s.autoFeet.empty()) feet.fail("expected body: [markers] entries, one per foot");
}

// forces.loads: {prefix: body} or auto (every column group, body "auto").
void parseLoadGroups(const ConfigNode& loads, ForcesSpec& f) {
  f.loadsWhere = loads.where();
  if (loads.isScalar()) {
    if (loads.string() != "auto")
      loads.fail("expected a map of column prefix: body, or 'auto', got '" + loads.string() + "'");
    f.autoGroups = true;
    return;
  }
  for (const auto& [prefix, body] : loads.entries()) f.groups.emplace_back(prefix, body.string());
  if (f.groups.empty()) loads.fail("expected column prefix: body entries, e.g. {R_: calcn_r, L_: calcn_l}");
}

void parseC3dPlates(const ConfigNode& node, ForcesSpec& f) {
  if (node.has("mot") || node.has("external_loads") || node.has("loads"))
    node.fail("expected either {mot, external_loads}, {mot, loads} or {c3d_plates}, not two of them");
  f.source = ForcesSpec::Source::C3dPlates;
  f.c3d = node.has("c3d") ? node["c3d"].path() : "";
  const ConfigNode plates = node["c3d_plates"];
  f.platesWhere = plates.where();
  if (!plates.isScalar()) {
    f.plates = parsePlates(plates);
  } else if (plates.string() == "auto") {
    f.autoPlates = true;
  } else {
    plates.fail("expected a map of plate: body, or 'auto', got '" + plates.string() + "'");
  }
}

void parseForces(const ConfigNode& node, Ts& spec) {
  node.rejectUnknownKeys({"mot", "external_loads", "loads", "c3d", "c3d_plates", "feet", "free_moments"});
  ForcesSpec& f = spec.forces;
  f.where = node.where();
  if (node.has("feet")) parseFeet(node["feet"], spec.settings);
  if (node.has("free_moments")) {
    const std::string m = node["free_moments"].string();
    if (m != "measured" && m != "none") node["free_moments"].fail("expected 'measured' or 'none', got '" + m + "'");
    spec.settings.freeMoments = m == "measured";
  }
  if (node.has("c3d_plates")) return parseC3dPlates(node, f);
  f.mot = node["mot"].path();
  if (node.has("loads")) {
    if (node.has("external_loads")) node.fail("expected either {mot, external_loads} or {mot, loads}, not both");
    f.source = ForcesSpec::Source::MotLoads;
    return parseLoadGroups(node["loads"], f);
  }
  f.source = ForcesSpec::Source::MotExternalLoads;
  f.externalLoads = node["external_loads"].path();
}

std::string showForces(const Ts& spec) {
  const ForcesSpec& f = spec.forces;
  std::string out;
  const auto add = [&](const std::string& key, const std::string& value) {
    out += (out.empty() ? "{" : ", ") + key + ": " + value;
  };
  switch (f.source) {
    case ForcesSpec::Source::None:
      return "~";
    case ForcesSpec::Source::MotExternalLoads:
      add("mot", showPath(f.mot));
      add("external_loads", showPath(f.externalLoads));
      break;
    case ForcesSpec::Source::MotLoads: {
      add("mot", showPath(f.mot));
      std::string groups;
      for (const auto& [prefix, body] : f.groups) groups += (groups.empty() ? "{" : ", ") + prefix + ": " + body;
      add("loads", f.autoGroups ? "auto" : groups + "}");
      break;
    }
    case ForcesSpec::Source::C3dPlates: {
      if (!f.c3d.empty()) add("c3d", showPath(f.c3d));
      std::string plates;
      for (const auto& [n, body] : f.plates) plates += (plates.empty() ? "{" : ", ") + std::to_string(n) + ": " + body;
      add("c3d_plates", f.autoPlates ? "auto" : plates + "}");
      break;
    }
  }
  if (!spec.settings.autoFeet.empty()) {
    std::string feet;
    for (const auto& [body, markers] : spec.settings.autoFeet)
      feet += (feet.empty() ? "{" : ", ") + body + ": " + config::showList(markers);
    add("feet", feet + "}");
  }
  add("free_moments", spec.settings.freeMoments ? "measured" : "none");
  return out + "}";
}

void declareFiles(config::Schema<Ts>& s) {
  s.path(
      "markers", false, "the trial's markers (.trc or .c3d); required",
      [](Ts& c, const std::string& v) { c.markers = v; }, [](const Ts& c) { return showPath(c.markers); });
  s.structure(
      "forces",
      "the ground reactions: {mot, external_loads: OpenSim ExternalLoads.xml}, {mot, loads: {prefix: body} | auto}, "
      "or {c3d_plates: {n: body} | auto, c3d: file (default: the markers)}; feet: {body: [markers]} for auto, "
      "free_moments: measured | none",
      [](Ts& c, const ConfigNode& n) { parseForces(n, c); }, showForces);
  s.structure(
      "lab_frame", "{up: axis, forward: axis}: the lab's vertical and walking direction (X, Y or Z, signed)",
      [](Ts& c, const ConfigNode& n) { parseLabFrame(n, c.settings); },
      [](const Ts& c) { return "{up: " + c.settings.labUp + ", forward: " + c.settings.labForward + "}"; });
}

void declareConditioning(config::Schema<Ts>& s) {
  s.numberAt(
      "filter.markers_hz", "Hz", config::atLeast(0), "markers' zero-lag low-pass cut-off (0: none)",
      [](Ts& c, double v, const ConfigNode& n) {
        c.settings.markersHz = v;
        c.settings.markersHzWhere = n.where();
      },
      [](const Ts& c) { return show(c.settings.markersHz); });
  s.numberAt(
      "filter.forces_hz", "Hz", config::atLeast(0), "the loads' cut-off (0: none)",
      [](Ts& c, double v, const ConfigNode& n) {
        c.settings.forcesHz = v;
        c.settings.forcesHzWhere = n.where();
      },
      [](const Ts& c) { return show(c.settings.forcesHz); });
  s.integer(
      "filter.order", "", {2, 16, false, false, ""}, "the zero-lag Butterworth filter's order, even",
      [](Ts& c, int v) { c.settings.filterOrder = v; }, [](const Ts& c) { return show(c.settings.filterOrder); });
  s.number(
      "cop_threshold_n", "N", config::atLeast(0), "below this vertical force a load has no centre of pressure",
      [](Ts& c, double v) { c.settings.copThreshold = v; }, [](const Ts& c) { return show(c.settings.copThreshold); });
  s.number(
      "events.min_contact_s", "s", config::atLeast(0), "a plate contact shorter than this is not a stance",
      [](Ts& c, double v) { c.settings.events.minContact_s = v; },
      [](const Ts& c) { return show(c.settings.events.minContact_s); });
  s.number(
      "events.min_gap_s", "s", config::atLeast(0), "a gap shorter than this between contacts merges them",
      [](Ts& c, double v) { c.settings.events.minGap_s = v; },
      [](const Ts& c) { return show(c.settings.events.minGap_s); });
  s.text(
      "resample_forces", {"markers", "none"}, "resample the loads onto the marker frames",
      [](Ts& c, const std::string& v) { c.settings.resampleForcesToMarkers = v == "markers"; },
      [](const Ts& c) { return std::string(c.settings.resampleForcesToMarkers ? "markers" : "none"); });
  for (const auto& [key, unit, member] : {std::tuple{"marker_m", "m", &io::PlausibleRanges::marker_m},
                                          std::tuple{"force_n", "N", &io::PlausibleRanges::force_n},
                                          std::tuple{"cop_m", "m", &io::PlausibleRanges::cop_m},
                                          std::tuple{"torque_nm", "N m", &io::PlausibleRanges::torque_nm}}) {
    const auto m = member;
    s.number(
        std::string("plausibility.") + key, unit, config::above(0),
        "beyond this |value| a sample is implausible (markers masked, loads refused)",
        [m](Ts& c, double v) { c.settings.plausible.*m = v; },
        [m](const Ts& c) { return show(c.settings.plausible.*m); });
  }
}

void declareWindow(config::Schema<Ts>& s) {
  s.structure(
      "window",
      "auto | {auto: cycle, gait_cycle: right|left|any|body} | {auto: span, max_s: s (2.5)} | {start: s, end: s} | "
      "{gait_cycle: right|left|first, require_force_data: bool, events: c3d|forces}; absent: the whole trial",
      [](Ts& c, const ConfigNode& n) { parseWindow(n, c.settings); },
      [](const Ts& c) { return showWindow(c.settings); });
  s.rule([](const Ts& c, const ConfigNode& node) {
    if (c.settings.filterOrder % 2)
      node["filter"]["order"].fail("expected an even zero-lag filter order 2..16, got " +
                                   std::to_string(c.settings.filterOrder));
  });
}

config::Schema<Ts> buildSchema() {
  config::Schema<Ts> s("trial");
  declareFiles(s);
  declareConditioning(s);
  declareWindow(s);
  return s;
}

}  // namespace

const config::Schema<TrialSpec>& trialSchema() {
  static const config::Schema<TrialSpec> s = buildSchema();
  return s;
}

namespace {

/// The section by its schema, the events' contact threshold the loads' (one setting, two users).
TrialSpec parseSection(const ConfigNode& node) {
  TrialSpec spec = trialSchema().parse(node, TrialSpec{});
  spec.settings.events.threshold_n = spec.settings.copThreshold;
  return spec;
}

}  // namespace

TrialSettings parseTrialSettings(const ConfigNode& node) {
  return node.present() ? parseSection(node).settings : TrialSettings{};
}

TrialSpec parseTrialSpec(const ConfigNode& node) {
  TrialSpec spec = parseSection(node);
  spec.where = node.where();
  spec.windowWhere = node.has("window") ? node["window"].where() : node.where() + ".window";
  if (!node.has("markers")) node.fail("missing required key 'markers'");
  const ConfigNode markersNode = node["markers"];
  spec.markersWhere = markersNode.where();
  const std::string ext = lowerExtension(spec.markers);
  if (ext != "trc" && ext != "c3d")
    markersNode.fail("expected a .trc or .c3d file, got '" + markersNode.string() + "'");
  if (spec.forces.source == ForcesSpec::Source::C3dPlates && spec.forces.c3d.empty() && ext != "c3d")
    node["forces"].fail("c3d_plates needs forces.c3d when the markers are not a C3D file");
  if (spec.settings.labEvents) {
    spec.eventsWhere = node["window"]["events"].where();
    if (ext != "c3d") node["window"]["events"].fail("events: c3d needs a .c3d markers file, got " + spec.markers);
  }
  return spec;
}

std::string printTrialSpec(const TrialSpec& spec) { return trialSchema().print(spec); }

std::string trialConfigMarkdown() {
  return "## The `trial:` section (every command that reads a trial)\n\n"
         "Generated from the schema (`src/trial/trial_schema.cpp`); the data formats, the repairs and\n"
         "`window: auto`: [trial-data.md](trial-data.md).\n\n" +
         trialSchema().markdown(TrialSpec{});
}

}  // namespace rea::prep
