#include "rea/prep/ik_config.hpp"

#include <chrono>
#include <cstdio>

#include "rea/model/urdf_loader.hpp"
#include "rea/prep/markers.hpp"

namespace rea::prep {

namespace {

MarkerWeights parseWeights(const config::ConfigNode& n) {
  MarkerWeights w;
  if (!n.present()) return w;
  n.rejectUnknownKeys({"default", "groups", "markers"});
  w.default_weight = n.get<double>("default", 1.0);
  if (w.default_weight < 0) n["default"].fail("expected a weight >= 0");
  for (const char* key : {"groups", "markers"}) {
    const config::ConfigNode m = n.optional(key);
    for (const auto& [name, value] : m.entries()) {
      const double v = value.nonNegative();
      (std::string(key) == "groups" ? w.groups : w.markers)[name] = v;
    }
  }
  return w;
}

std::string fmt(const char* f, double a, double b, double c) {
  char buf[128];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

}  // namespace

IkRunConfig parseIkConfig(const config::ConfigNode& n) {
  n.rejectUnknownKeys({"model", "marker_set", "weights", "joint_limits", "best_case", "output"});
  IkRunConfig c;
  c.model_path = n["model"].path();
  c.marker_set_path = n["marker_set"].path();
  c.weights = parseWeights(n.optional("weights"));
  c.options.joint_limits = n.get<bool>("joint_limits", true);
  for (const auto& [name, list] : n.optional("best_case").entries()) {
    c.best_case[name] = list.strings();
    if (c.best_case[name].size() < 3) list.fail("a free-body cluster needs at least 3 markers");
  }
  const config::ConfigNode out = n["output"];
  out.rejectUnknownKeys({"dir", "name"});
  c.output_dir = out["dir"].path();
  c.output_name = out.get("name", "ik");
  return c;
}

IkRunResult runIk(const IkRunConfig& cfg, const Trial& trial) {
  IkRunResult r;
  const model::Model model = model::loadUrdfFile(cfg.model_path);
  const model::MarkerSet set = model::loadMarkerSet(cfg.marker_set_path);
  set.checkAgainst(model);
  std::vector<std::string> known;
  for (const auto& m : set.markers)
    if (!m.static_only) known.push_back(m.name);
  checkMarkerNames(trial.markers, known, &r.warnings);
  const FrameIk ik(model, set, trial.markers.names, cfg.weights, cfg.options);
  const auto t0 = std::chrono::steady_clock::now();
  r.sequence = solveSequence(ik, trial.markers);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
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

std::string formatIkReport(const IkRunConfig& cfg, const Trial& trial, const IkRunResult& r) {
  std::string s = "rea_ik report\n\nmodel: " + cfg.model_path + "\nmarker set: " +
                  cfg.marker_set_path + "\nwindow: " +
                  fmt("%.3f - %.3f s, %.0f frames", trial.window.start, trial.window.end,
                      double(r.sequence.q.rows())) +
                  "\nsolve time: " + fmt("%.2f s (%.2f ms per frame, %.0f frames unconverged)", r.seconds,
                                         1000.0 * r.seconds / std::max<double>(1, r.sequence.q.rows()),
                                         r.sequence.unconverged_frames) +
                  "\n\nmarker distance errors (mm)\n";
  s += "segment   RMS     max  worst-frame RMS  markers\n";
  for (const std::string& g : reportGroups()) {
    const ErrorStats e = groupStats(r.sequence, g);
    if (!e.samples) continue;
    char line[160];
    std::snprintf(line, sizeof line, "%-7s %6.1f %7.1f %16.1f  %d\n", g.c_str(), 1000 * e.rms,
                  1000 * e.max, 1000 * e.worst_frame_rms,
                  e.samples / std::max<int>(1, int(r.sequence.q.rows())));
    s += line;
  }
  if (!r.best_case.empty()) {
    s += "\nfree-body best case (Söderkvist & Wedin) vs IK, same markers (mm)\n";
    s += "cluster            best RMS  IK RMS  difference\n";
    for (const BestCaseRow& b : r.best_case) {
      char line[160];
      std::snprintf(line, sizeof line, "%-18s %8.2f %7.2f %11.2f\n", b.name.c_str(),
                    1000 * b.best.rms, 1000 * b.ik.rms, 1000 * (b.ik.rms - b.best.rms));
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
