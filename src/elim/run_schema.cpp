// The `rea:` section of a run config, declared once (config/schema.hpp): every key with its kind,
// unit, default (from RunConfig's own), range and documentation. parseRunConfig, --print-config,
// docs/config.md and the batch's path keys all come from this table.
#include "rea/elim/run_schema.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <thread>

#include "rea/elim/curves.hpp"
#include "rea/io/output_set.hpp"
#include "rea/ik/ik_config.hpp"
#include "rea/scale/scale.hpp"

namespace rea::elim {

namespace {

using config::above;
using config::atLeast;
using config::ConfigNode;
using config::quoted;
using config::Range;
using config::show;
using config::showList;
using config::showMap;
using config::showPairs;
using config::weightMap;
using Rc = RunConfig;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = M_PI / 180.0;

Range upTo(double hi, const std::string& why) { return {0.0, hi, true, false, why}; }

int machineThreads() { return int(std::max(1u, std::thread::hardware_concurrency())); }

void declareInputs(config::Schema<Rc>& s) {
  s.path(
      "model", true, "the subject model (URDF): rea_scale's, or a calibrated one",
      [](Rc& c, const std::string& v) { c.model_path = v; },
      [](const Rc& c) { return config::showPath(c.model_path); });
  s.path(
      "marker_set", true, "its marker set (YAML: marker -> body, offset, group)",
      [](Rc& c, const std::string& v) { c.marker_set_path = v; },
      [](const Rc& c) { return config::showPath(c.marker_set_path); });
  s.path(
      "initial_motion", false, "the initial motion (.mot from rea_ik); none: the REA solves the window's IK",
      [](Rc& c, const std::string& v) { c.initial_motion = v; },
      [](const Rc& c) { return config::showPath(c.initial_motion); });
  s.number(
      "ik_weights.default", "", atLeast(0), "IK weight of a marker no group or marker entry names",
      [](Rc& c, double v) { c.ik_weights.default_weight = v; },
      [](const Rc& c) { return show(c.ik_weights.default_weight); });
  s.structure(
      "ik_weights.groups", "IK weight per marker group (foot, pelvis, shank, thigh, arm, trunk)",
      [](Rc& c, const ConfigNode& n) {
        for (const auto& [k, v] : weightMap(n)) c.ik_weights.groups[k] = v;
      },
      [](const Rc& c) { return showMap(c.ik_weights.groups); });
  s.structure(
      "ik_weights.markers", "IK weight per marker name",
      [](Rc& c, const ConfigNode& n) {
        for (const auto& [k, v] : weightMap(n)) c.ik_weights.markers[k] = v;
      },
      [](const Rc& c) { return showMap(c.ik_weights.markers); });
  s.text(
      "mods", {},
      "the paper's modifications: any of 1234 (1 weights, 2 curves, 3 gains, 4 parameters); 0: original REA",
      [](Rc& c, const std::string& v) { c.mods = ModSwitches::parse(v); },
      [](const Rc& c) { return quoted(c.mods.label() == "none" ? "0" : c.mods.label()); });
  s.structure(
      "curves.harmonics",
      "Eq. 3's harmonics of the window: auto (the fewest from the paper's 8 whose curves follow the initial motion "
      "within 1 deg and 3 mm RMS: 8 for one gait cycle, about 8 per cycle for longer windows) or a whole number 1..40",
      [](Rc& c, const ConfigNode& n) {
        if (n.isScalar() && n.string() == "auto") {
          c.curve_harmonics = 0;
          return;
        }
        const int v = n.integer();
        if (v < 1 || v > kMaxHarmonics)
          n.fail("expected auto or a whole number in 1.." + std::to_string(kMaxHarmonics) + ", got " +
                 std::to_string(v));
        c.curve_harmonics = v;
        c.curve_harmonics_where = n.where();
      },
      [](const Rc& c) { return c.curve_harmonics ? show(c.curve_harmonics) : std::string("auto"); });
}

void declareIntegrator(config::Schema<Rc>& s) {
  s.text(
      "integrator.type", {"rk4", "cvodes"}, "fixed-step RK4 or CVODES (Adams)",
      [](Rc& c, const std::string& v) { c.integrator.kind = v == "rk4" ? Integrator::Rk4 : Integrator::Cvodes; },
      [](const Rc& c) { return std::string(c.integrator.kind == Integrator::Rk4 ? "rk4" : "cvodes"); });
  s.integer(
      "integrator.substeps", "", {1, 1000, false, false, ""}, "RK4 steps per marker-frame interval",
      [](Rc& c, int v) { c.integrator.substeps = v; }, [](const Rc& c) { return show(c.integrator.substeps); });
  s.number(
      "integrator.rtol", "", upTo(1e-2, "a relative tolerance that still integrates"), "CVODES relative tolerance",
      [](Rc& c, double v) { c.integrator.rtol = v; }, [](const Rc& c) { return show(c.integrator.rtol); });
  s.number(
      "integrator.atol", "", upTo(1e-2, "an absolute tolerance that still integrates"), "CVODES absolute tolerance",
      [](Rc& c, double v) { c.integrator.atol = v; }, [](const Rc& c) { return show(c.integrator.atol); });
}

void declareWeights(config::Schema<Rc>& s) {
  s.structure(
      "weights.roles", "Mod 1 weight per marker role (hindfoot, toe, shoulder, pelvis, thigh, shank, arm, head, trunk)",
      [](Rc& c, const ConfigNode& n) {
        n.rejectUnknownKeys({"hindfoot", "toe", "shoulder", "pelvis", "thigh", "shank", "arm", "head", "trunk"});
        for (const auto& [role, value] : weightMap(n))
          for (auto& entry : c.weighting.roles)
            if (entry.first == role) entry.second = value;
      },
      [](const Rc& c) { return showPairs(c.weighting.roles); });
  s.number(
      "weights.original.lower_body", "", atLeast(0), "the original REA's weight of lower-body markers",
      [](Rc& c, double v) { c.weighting.original_lower_body = v; },
      [](const Rc& c) { return show(c.weighting.original_lower_body); });
  s.number(
      "weights.original.upper_body", "", atLeast(0), "the original REA's weight of the other markers",
      [](Rc& c, double v) { c.weighting.original_upper_body = v; },
      [](const Rc& c) { return show(c.weighting.original_upper_body); });
  s.structure(
      "weights.markers", "weight per marker name, overriding its role (both modes)",
      [](Rc& c, const ConfigNode& n) { c.weighting.markers = weightMap(n); },
      [](const Rc& c) { return showPairs(c.weighting.markers); });
  s.number(
      "weights.promoted_fraction", "", {0, 1, true, false, "of the body's largest weight"},
      "weight of a marker Mod 1 promotes to keep its body's weighted markers non-collinear",
      [](Rc& c, double v) { c.weighting.promoted_fraction = v; },
      [](const Rc& c) { return show(c.weighting.promoted_fraction); });
}

void declareGains(config::Schema<Rc>& s) {
  s.number(
      "gains.fixed_kp", "1/s²", above(0), "position gain without Mod 3", [](Rc& c, double v) { c.gains.fixed_kp = v; },
      [](const Rc& c) { return show(c.gains.fixed_kp); });
  s.number(
      "gains.fixed_kv", "1/s", above(0), "velocity gain without Mod 3", [](Rc& c, double v) { c.gains.fixed_kv = v; },
      [](const Rc& c) { return show(c.gains.fixed_kv); });
  s.number(
      "gains.initial_kp", "1/s²", above(0), "Mod 3's initial position gains",
      [](Rc& c, double v) { c.gains.initial_kp = v; }, [](const Rc& c) { return show(c.gains.initial_kp); });
  s.structure(
      "gains.kp_bounds", "Mod 3's bounds on the position gains, [lower, upper], 0 < lower < upper",
      [](Rc& c, const ConfigNode& n) {
        const std::vector<double> b = n.numbers(2);
        if (!(b[0] > 0 && b[0] < b[1])) n.fail("expected [lower, upper] with 0 < lower < upper");
        c.gains.lower_kp = b[0];
        c.gains.upper_kp = b[1];
      },
      [](const Rc& c) { return "[" + show(c.gains.lower_kp) + ", " + show(c.gains.upper_kp) + "]"; });
}

void declareParameters(config::Schema<Rc>& s) {
  const std::string positive = "a bound that keeps every mass and inertia positive";
  const std::string inside = "millimetres a segment's own size allows";
  s.number(
      "parameters.mass_fraction", "", upTo(0.9, positive), "Mod 4: masses within ± this fraction",
      [](Rc& c, double v) { c.mod4.mass_fraction = v; }, [](const Rc& c) { return show(c.mod4.mass_fraction); });
  s.number(
      "parameters.inertia_fraction", "", upTo(0.9, positive), "Mod 4: principal inertias within ± this fraction",
      [](Rc& c, double v) { c.mod4.inertia_fraction = v; }, [](const Rc& c) { return show(c.mod4.inertia_fraction); });
  s.number(
      "parameters.com_mm", "mm", upTo(100, inside), "Mod 4: centres of mass within ± this",
      [](Rc& c, double v) { c.mod4.com_m = v / 1000.0; }, [](const Rc& c) { return show(1000.0 * c.mod4.com_m); });
  s.number(
      "parameters.joint_position_mm", "mm", upTo(100, inside), "Mod 4: joint origins within ± this",
      [](Rc& c, double v) { c.mod4.joint_position_m = v / 1000.0; },
      [](const Rc& c) { return show(1000.0 * c.mod4.joint_position_m); });
  s.number(
      "parameters.joint_orientation_deg", "deg", upTo(45, "degrees"), "Mod 4: joint orientations within ± this",
      [](Rc& c, double v) { c.mod4.joint_orientation_rad = v * kDeg; },
      [](const Rc& c) { return show(c.mod4.joint_orientation_rad / kDeg); });
  s.structure(
      "parameters.joints", "Mod 4's joints (coordinates of the model; each must exist when given)",
      [](Rc& c, const ConfigNode& n) {
        c.mod4.joints = n.strings();
        c.mod4.joints_where = n.where();
      },
      [](const Rc& c) { return showList(c.mod4.joints); });
  s.boolean(
      "parameters.hold_total_mass", "Mod 4: rescale the masses to hold the total",
      [](Rc& c, bool v) { c.mod4.hold_total_mass = v; }, [](const Rc& c) { return show(c.mod4.hold_total_mass); });
  s.number(
      "parameters.total_mass_kg", "kg", atLeast(0), "with hold_total_mass: the total (0: the model's own)",
      [](Rc& c, double v) { c.mod4.total_mass_kg = v; }, [](const Rc& c) { return show(c.mod4.total_mass_kg); });
}

void declareCost(config::Schema<Rc>& s) {
  s.number(
      "cost.periodicity", "1/rad²", atLeast(0), "weight of the start-to-end periodicity rows",
      [](Rc& c, double v) { c.cost.periodicity = v; }, [](const Rc& c) { return show(c.cost.periodicity); });
  s.number(
      "cost.periodicity_tolerance_deg", "deg", atLeast(0), "periodicity within this costs nothing",
      [](Rc& c, double v) { c.cost.periodicity_tolerance_rad = v * kDeg; },
      [](const Rc& c) { return show(c.cost.periodicity_tolerance_rad / kDeg); });
  s.number(
      "cost.parameter_deviation", "", atLeast(0), "weight pulling Mod 4's parameters toward their initial values",
      [](Rc& c, double v) { c.cost.parameter_deviation = v; },
      [](const Rc& c) { return show(c.cost.parameter_deviation); });
  s.number(
      "cost.gain_deviation", "", atLeast(0), "weight pulling Mod 3's gains toward their initial values (log)",
      [](Rc& c, double v) { c.cost.gain_deviation = v; }, [](const Rc& c) { return show(c.cost.gain_deviation); });
  s.number(
      "cost.joint_limits", "1/rad²", atLeast(0), "weight of the joint-limit soft bound (0: off)",
      [](Rc& c, double v) { c.cost.joint_limits = v; }, [](const Rc& c) { return show(c.cost.joint_limits); });
}

void declareSolver(config::Schema<Rc>& s) {
  s.integer(
      "solver.max_iterations", "", {0, 100000, false, false, ""}, "cap of the enhanced solve's iterations",
      [](Rc& c, int v) { c.solver.max_iterations = v; }, [](const Rc& c) { return show(c.solver.max_iterations); });
  s.number(
      "solver.function_tolerance", "", upTo(1, "a relative change"),
      "converged when the cost changes less than this of itself",
      [](Rc& c, double v) { c.solver.function_tolerance = v; },
      [](const Rc& c) { return show(c.solver.function_tolerance); });
  s.number(
      "solver.gradient_tolerance", "", upTo(1, "a relative gradient"), "Ceres's gradient tolerance",
      [](Rc& c, double v) { c.solver.gradient_tolerance = v; },
      [](const Rc& c) { return show(c.solver.gradient_tolerance); });
  s.number(
      "solver.parameter_tolerance", "", upTo(1, "a relative step"), "Ceres's step tolerance",
      [](Rc& c, double v) { c.solver.parameter_tolerance = v; },
      [](const Rc& c) { return show(c.solver.parameter_tolerance); });
  s.structure(
      "solver.threads", "sensitivity threads, 1 to this machine's hardware threads",
      [](Rc& c, const ConfigNode& n) {
        const int v = n.integer(), machine = machineThreads();
        if (v < 1 || v > machine)
          n.fail("expected a whole number in 1.." + std::to_string(machine) +
                 " (this machine's hardware threads), got " + std::to_string(v));
        c.solver.threads = v;
      },
      [](const Rc& c) { return show(c.solver.threads); });
  s.boolean(
      "solver.progress", "one line per iteration on stderr", [](Rc& c, bool v) { c.solver.progress = v; },
      [](const Rc& c) { return show(c.solver.progress); });
  s.boolean(
      "solver.projected_line_search", "Ceres's projected line search after bounded steps",
      [](Rc& c, bool v) { c.solver.projected_line_search = v; },
      [](const Rc& c) { return show(c.solver.projected_line_search); });
  s.boolean(
      "solver.nonmonotonic_steps", "Ceres's non-monotonic steps",
      [](Rc& c, bool v) { c.solver.nonmonotonic_steps = v; },
      [](const Rc& c) { return show(c.solver.nonmonotonic_steps); });
  s.number(
      "solver.horizon.start_s", "s", atLeast(0), "the growing horizon's first stage (0: the whole window at once)",
      [](Rc& c, double v) { c.solver.horizon_start_s = v; },
      [](const Rc& c) { return show(c.solver.horizon_start_s); });
  s.number(
      "solver.horizon.growth", "", above(1), "each stage this many times longer than the last",
      [](Rc& c, double v) { c.solver.horizon_growth = v; }, [](const Rc& c) { return show(c.solver.horizon_growth); });
  s.text(
      "solver.strategy", {"horizon", "whole", "both"},
      "the enhanced solve: over a growing horizon (the whole window where a stage diverges), the whole window at once, "
      "or both (the lower cost kept, twice the time)",
      [](Rc& c, const std::string& v) { c.solver.strategy = v; }, [](const Rc& c) { return c.solver.strategy; });
  s.boolean(
      "warm_start.enabled", "with Mods 2-4: solve for the initial state alone first (the original REA's variables)",
      [](Rc& c, bool v) { c.warm_start = v; }, [](const Rc& c) { return show(c.warm_start); });
  s.integer(
      "warm_start.max_iterations", "", {0, 100000, false, false, ""},
      "a cap only: the warm start runs to its own convergence", [](Rc& c, int v) { c.warm_start_iterations = v; },
      [](const Rc& c) { return show(c.warm_start_iterations); });
}

void declareLoads(config::Schema<Rc>& s) {
  s.text(
      "load_registration.mode", {"none", "mean_residuals", "least_squares"},
      "register the loads to the initial motion: not, one transform for all plates, or one per plate",
      [](Rc& c, const std::string& v) { c.registration.mode = v; }, [](const Rc& c) { return c.registration.mode; });
  s.number(
      "load_registration.max_cop_mm", "mm", above(0), "beyond this offset a plate is not registered (warned)",
      [](Rc& c, double v) { c.registration.max_cop_m = v / 1000.0; },
      [](const Rc& c) { return show(1000.0 * c.registration.max_cop_m); });
  s.number(
      "load_registration.max_free_moment_Nm", "N m", above(0),
      "beyond this yaw moment a plate is not registered (warned)",
      [](Rc& c, double v) { c.registration.max_yaw_Nm = v; },
      [](const Rc& c) { return show(c.registration.max_yaw_Nm); });
  s.boolean(
      "load_registration.tilt",
      "also fit each plate's tilt: a horizontal force in proportion to its vertical load that zeroes the mean "
      "horizontal residual force",
      [](Rc& c, bool v) { c.registration.fit_tilt = v; }, [](const Rc& c) { return show(c.registration.fit_tilt); });
  s.number(
      "load_registration.max_tilt_deg", "deg", {0, 45, true, true, ""},
      "beyond this tilt a plate's force is not tilted (warned)",
      [](Rc& c, double v) { c.registration.max_tilt_deg = v; },
      [](const Rc& c) { return show(c.registration.max_tilt_deg); });
  s.text(
      "unmeasured_stance.mode", {"estimate", "none"},
      "a stance no plate measures: the contact load the root equations need (Eq. 1e), or no load",
      [](Rc& c, const std::string& v) { c.unmeasured.estimate = v == "estimate"; },
      [](const Rc& c) { return std::string(c.unmeasured.estimate ? "estimate" : "none"); });
  s.number(
      "unmeasured_stance.cost_ratio", "", above(0),
      "κ of Eq. 1e: per unit of whole-body acceleration, how much cheaper the load is than δq̈",
      [](Rc& c, double v) { c.unmeasured.cost_ratio = v; }, [](const Rc& c) { return show(c.unmeasured.cost_ratio); });
  s.number(
      "unmeasured_stance.ramp_s", "s", atLeast(0),
      "the estimated load ramps in and out over this where the foot lands and lifts",
      [](Rc& c, double v) { c.unmeasured.ramp_s = v; }, [](const Rc& c) { return show(c.unmeasured.ramp_s); });
}

void declareOutputs(config::Schema<Rc>& s) {
  s.structure(
      "best_case",
      "free-body best cases: name -> at least three distinct markers (default: each foot's weighted markers)",
      [](Rc& c, const ConfigNode& n) {
        for (const auto& [name, list] : n.entries()) {
          std::vector<std::string>& markers = c.best_case[name] = list.strings();
          std::vector<std::string> distinct = markers;
          std::sort(distinct.begin(), distinct.end());
          distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
          if (distinct.size() < 3) list.fail("expected at least 3 distinct markers (a rigid-body fit)");
          if (distinct.size() < markers.size()) list.fail("names a marker more than once");
        }
      },
      [](const Rc& c) {
        std::string out = "{";
        for (const auto& [k, v] : c.best_case) out += (out.size() > 1 ? ", " : "") + k + ": " + showList(v);
        return out + "}";
      });
  s.path(
      "output.dir", true, "the output folder (one result set, written whole or not at all)",
      [](Rc& c, const std::string& v) { c.output_dir = v; },
      [](const Rc& c) { return config::showPath(c.output_dir); });
  s.text(
      "output.name", {}, "the output files' stem", [](Rc& c, const std::string& v) { c.output_name = v; },
      [](const Rc& c) { return quoted(c.output_name); });
  s.rule([](const Rc& c, const ConfigNode& node) {
    try {
      if (c.output_name.empty()) throw io::InputError("output name is empty");
      io::checkOutputName(c.output_name + "_rea.mot");
    } catch (const io::InputError& e) {
      node["output"]["name"].fail(std::string("expected a plain, non-empty file name stem: ") + e.what());
    }
  });
}

config::Schema<Rc> buildSchema() {
  config::Schema<Rc> s("rea");
  declareInputs(s);
  declareIntegrator(s);
  declareWeights(s);
  declareGains(s);
  declareParameters(s);
  declareCost(s);
  declareSolver(s);
  declareLoads(s);
  declareOutputs(s);
  return s;
}

}  // namespace

const config::Schema<RunConfig>& runConfigSchema() {
  static const config::Schema<RunConfig> s = buildSchema();
  return s;
}

RunConfig parseRunConfig(const ConfigNode& node) {
  RunConfig start;
  start.config_file = node.file();
  try {
    RunConfig c = runConfigSchema().parse(node, start);
    c.integrator.threads = c.solver.threads = std::min(c.solver.threads, machineThreads());
    if (node.has("load_registration")) c.registration.where = node["load_registration"].where();
    return c;
  } catch (const std::invalid_argument& e) {  // ModSwitches::parse
    node["mods"].fail(e.what());
  }
  return start;
}

std::string printRunConfig(const RunConfig& c) { return runConfigSchema().print(c); }

std::string runConfigMarkdown() {
  return "# The config sections `rea:`, `ik:`, `trial:` and `scale:`\n\n"
         "Generated from their schemas by `rea_calibrate --config-docs`; a test fails when this file is\n"
         "stale. Paths are relative to the config file.\n\n"
         "## The `rea:` section (rea_calibrate, rea_track)\n\n"
         "From `src/elim/run_schema.cpp`; `rea_calibrate --config FILE --print-config` prints the\n"
         "effective config, defaults filled.\n\n" +
         runConfigSchema().markdown(RunConfig{}) + "\n" + prep::ikConfigMarkdown() + "\n" +
         prep::trialConfigMarkdown() + "\n" + prep::scaleConfigMarkdown();
}

}  // namespace rea::elim
