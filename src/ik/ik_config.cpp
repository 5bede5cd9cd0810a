#include "rea/ik/ik_config.hpp"

#include <chrono>
#include <cstdio>

#include "rea/model/urdf_loader.hpp"
#include "rea/trial/markers.hpp"

namespace rea::prep {

namespace {

std::string fmt(const char* f, double a, double b, double c) {
  char buf[128];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

}  // namespace

double forcePlateMass(const io::GroundReactions& loads, double g) {
  if (loads.forces.empty() || loads.numSamples() == 0) return 0.0;
  return loads.totalForce().row(1).mean() / g;  // model frame: Y up
}

namespace {

// Loads on bodies the model does not have are configuration errors (a typo like calcn_left).
void checkLoadBodies(const model::Model& model, const Trial& trial, const std::string& model_path) {
  for (const io::AppliedForce& load : trial.loads.forces) {
    if (model.links.count(load.body)) continue;
    std::string feet;
    for (const auto& [name, link] : model.links)
      if (name.rfind("calcn", 0) == 0 || name.rfind("toes", 0) == 0) feet += (feet.empty() ? "" : ", ") + name;
    throw config::ConfigError(trial.settings.forcesWhere + ": " + load.name + " acts on body '" + load.body +
                              "', which the model " + model_path + " does not have (its feet: " + feet + ")");
  }
}

// Force-plate mass, stances and loads, plate-foot assignment and lab axes, checked against the
// markers. The contact check's warnings name every unmeasured stance, those plateMass leaves out
// included, so plateMass's own warnings would repeat them.
void checkTrial(const Trial& trial, const model::MarkerSet& set, IkRunResult& r) {
  const std::vector<FootTrack> feet = footTracks(set, trial.markers.names);
  r.plate_mass = plateMass(trial, feet);
  r.force_plate_mass = r.plate_mass.mass_kg;
  for (const std::vector<std::string>& ws :
       {checkContacts(trial, feet).warnings, checkPlateFeet(trial, feet), checkLabAxes(trial, set)})
    r.warnings.insert(r.warnings.end(), ws.begin(), ws.end());
}

// The feet's stances as the markers give them, and whether a load measures each.
std::string stanceTable(const Trial& trial, const IkRunResult& r) {
  const ContactCheck contacts = checkContacts(trial, footTracks(r.marker_set, trial.markers.names));
  if (contacts.stances.empty()) return "";
  std::string s =
      std::string("\nstances from the foot markers (") + (trial.stancesOfWholeTrial ? "whole trial" : "window") + ")\n";
  for (const Stance& st : contacts.stances) {
    char line[200];
    std::snprintf(line, sizeof line, "  %-8s %7.3f - %7.3f s  lowest marker %6.3f m  %s (%.0f %% loaded)\n",
                  st.body.c_str(), st.start, st.end, st.floor_height, st.measured ? "measured  " : "unmeasured",
                  100.0 * st.coverage);
    s += line;
  }
  return s;
}

}  // namespace

IkRunResult runIk(const IkRunConfig& cfg, const Trial& trial) {
  IkRunResult r;
  const model::Model model = model::loadUrdfFile(cfg.model_path);
  r.model_mass = model.totalMass();
  checkLoadBodies(model, trial, cfg.model_path);
  model::MarkerSet set = model::loadMarkerSet(cfg.marker_set_path);
  set.checkAgainst(model);
  checkTrial(trial, set, r);
  for (const auto& name : cfg.refine_markers)
    if (set.find(name) < 0)
      throw model::ModelError(cfg.marker_set_path + ": refine_offsets names marker '" + name +
                              "', which the marker set does not list");
  std::vector<std::string> known;
  for (const auto& m : set.markers)
    if (!m.static_only) known.push_back(m.name);
  checkMarkerNames(trial.markers, known, &r.warnings);
  const auto t0 = std::chrono::steady_clock::now();
  r.sequence = solveSequence(FrameIk(model, set, trial.markers.names, cfg.weights, cfg.options), trial.markers);
  r.static_offsets = r.sequence;
  for (int it = 0; it < (cfg.refine_markers.empty() ? 0 : cfg.refine_iterations); ++it) {
    set = refineMarkerOffsets(model, set, r.sequence, trial.markers, cfg.refine_markers);
    // Each pass starts every frame from the previous pass's solution: no heading search, and
    // offsets change little between passes (bench/bench_ik.cpp: 1.38 -> 1.06 ms per frame).
    r.sequence =
        solveSequence(FrameIk(model, set, trial.markers.names, cfg.weights, cfg.options), trial.markers, &r.sequence);
  }
  r.marker_set = set;
  r.raw = trial.rawMarkers.numFrames() ? errorsAgainst(r.sequence, trial.rawMarkers) : r.sequence;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const FrameIk ik(model, set, trial.markers.names, cfg.weights, cfg.options);
  for (const auto& [name, markers] : cfg.best_case) {
    BestCaseRow row;
    row.name = name;
    row.best = statsOf(freeBodyErrors(ik, trial.markers, markers));
    row.ik = markerStats(r.sequence, markers);
    r.best_case.push_back(row);
  }
  if (r.sequence.unconverged_frames)
    r.warnings.push_back(std::to_string(r.sequence.unconverged_frames) +
                         " frames stopped at the iteration limit before converging");
  return r;
}

namespace {

std::string segmentTable(const IkSequence& seq) {
  std::string s = "segment   RMS     max  worst-frame RMS  markers\n";
  for (const std::string& g : reportGroups()) {
    const ErrorStats e = groupStats(seq, g);
    if (!e.samples) continue;
    char line[160];
    std::snprintf(line, sizeof line, "%-7s %6.1f %7.1f %16.1f  %d\n", g.c_str(), 1000 * e.rms, 1000 * e.max,
                  1000 * e.worst_frame_rms, e.samples / std::max<int>(1, int(seq.q.rows())));
    s += line;
  }
  return s;
}

// The headline against the markers as in the file; with a marker filter, the errors against the
// filtered markers (what IK fitted) follow, labelled.
std::string rawAndFiltered(const Trial& trial, const IkRunResult& r) {
  if (!(trial.settings.markersHz > 0))
    return "\nmarker distance errors (mm; markers not filtered: the raw markers of " + trial.settings.markersFile +
           " are the IK targets)\n" + segmentTable(r.raw);
  char hz[32];
  std::snprintf(hz, sizeof hz, "%g Hz", trial.settings.markersHz);
  return "\nmarker distance errors against the raw markers of " + trial.settings.markersFile +
         " (headline, as OpenSim reports) (mm)\n" + segmentTable(r.raw) +
         "\nmarker distance errors against the filtered markers (low-passed at " + hz + ", the IK targets) (mm)\n" +
         segmentTable(r.sequence);
}

}  // namespace

std::string formatIkReport(const IkRunConfig& cfg, const Trial& trial, const IkRunResult& r) {
  std::string s = "rea_ik report\n\nmodel: " + cfg.model_path + "\nmarker set: " + cfg.marker_set_path + "\nwindow: " +
                  fmt("%.3f - %.3f s, %.0f frames", trial.window.start, trial.window.end, double(r.sequence.q.rows())) +
                  "\nsolve time: " +
                  fmt("%.2f s (%.2f ms per frame, %.0f frames unconverged)", r.seconds,
                      1000.0 * r.seconds / std::max<double>(1, r.sequence.q.rows()), r.sequence.unconverged_frames) +
                  "\n";
  s += fmt("model mass: %.2f kg", r.model_mass, 0, 0);
  if (r.force_plate_mass > 0) {
    s += fmt("; force plates over the window: %.2f kg (%+.1f %%)", r.force_plate_mass,
             100.0 * (r.model_mass - r.force_plate_mass) / r.force_plate_mass, 0);
    s +=
        fmt("\n  from %.0f of %.0f force samples (%.0f %%): those where every foot the markers put on the ground "
            "is on a plate",
            r.plate_mass.samples_used, r.plate_mass.samples_total,
            100.0 * r.plate_mass.samples_used / std::max(1, r.plate_mass.samples_total));
    for (const auto& [a, b] : r.plate_mass.excluded)
      s += fmt("\n  left out: %.3f - %.3f s (a stance off the plates)", a, b, 0);
  }
  s += "\n" + (trial.hasForces() ? stanceTable(trial, r) : std::string());
  if (!cfg.refine_markers.empty()) {
    s += "\nmarker distance errors with the static-trial offsets, against the IK targets (mm)\n" +
         segmentTable(r.static_offsets);
    s += "\nafter re-estimating from this trial the offsets of:";
    for (const auto& m : cfg.refine_markers) s += " " + m;
    s += "\n";
  }
  s += rawAndFiltered(trial, r);
  if (!r.best_case.empty()) {
    s += "\nfree-body best case (Söderkvist & Wedin) vs IK, same markers (mm)\n";
    s += "cluster            best RMS  IK RMS  difference\n";
    for (const BestCaseRow& b : r.best_case) {
      char line[160];
      std::snprintf(line, sizeof line, "%-18s %8.2f %7.2f %11.2f\n", b.name.c_str(), 1000 * b.best.rms, 1000 * b.ik.rms,
                    1000 * (b.ik.rms - b.best.rms));
      s += line;
    }
  }
  if (!r.warnings.empty()) {
    s += "\nwarnings\n";
    for (const auto& w : r.warnings) s += "- " + w + "\n";
  }
  return s;
}

}  // namespace rea::prep
