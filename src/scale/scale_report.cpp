// The static-calibration report: plain text a person reads beside the outputs.
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

#include "rea/scale/scale.hpp"

namespace rea::prep {

namespace {

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string vec(const Eigen::Vector3d& p) {
  return "(" + fixed(p.x(), 4) + ", " + fixed(p.y(), 4) + ", " + fixed(p.z(), 4) + ")";
}

double rms(const std::vector<MarkerResidual>& rs, bool after, bool virtual_markers) {
  double sum = 0.0;
  int n = 0;
  for (const MarkerResidual& m : rs) {
    const double e = after ? m.after : m.before;
    if (m.virtual_marker != virtual_markers || !std::isfinite(e)) continue;
    sum += e * e;
    ++n;
  }
  return n ? std::sqrt(sum / n) : std::nan("");
}

void subjectSection(std::ostream& out, const ScaleConfig& c, const ScaleResult& r) {
  double model_mass = 0.0;
  for (const auto& l : r.description.links) model_mass += l.mass;
  out << "subject\n"
      << "  mass: " << fixed(r.mass_kg, 3) << " kg from " << r.mass_source << "\n"
      << "  model total mass: " << fixed(model_mass, 9) << " kg (de Leva 1996 mass fractions)\n"
      << "  height: " << fixed(c.subject.height_m, 3) << " m, sex: " << model::toString(c.subject.sex)
      << ", back model: " << model::toString(c.subject.back) << "\n\n";
}

void landmarkSection(std::ostream& out, const ScaleResult& r) {
  out << "landmarks (m, model world frame: X forward, Y up, Z right)\n";
  for (const auto& [name, p] : r.landmarks.points) out << "  " << name << ": " << vec(p) << "\n";
  for (const std::string& note : r.landmarks.notes) out << "  - " << note << "\n";
  out << "\n";
}

void lengthSection(std::ostream& out, const ScaleConfig& c, const ScaleResult& r) {
  out << "segment lengths and widths (m)";
  if (!c.reference.empty()) out << "; reference: " << (c.reference_source.empty() ? "config" : c.reference_source);
  out << "\n";
  char line[160];
  std::snprintf(line, sizeof line, "  %-16s %9s %10s %8s\n", "name", "measured", "reference", "ratio");
  out << line;
  for (const auto& [name, v] : r.lengths) {
    const auto it = c.reference.find(name);
    if (it == c.reference.end()) {
      std::snprintf(line, sizeof line, "  %-16s %9.4f\n", name.c_str(), v);
    } else {
      std::snprintf(line, sizeof line, "  %-16s %9.4f %10.4f %8.3f\n", name.c_str(), v, it->second, v / it->second);
    }
    out << line;
  }
  out << "\n";
}

// The after-calibration RMS per segment group (the marker set's groups), in rea_ik's order.
std::string groupLine(const ScaleResult& r) {
  std::map<std::string, std::pair<double, int>> sums;
  for (const MarkerResidual& m : r.residuals) {
    const int i = r.markers.find(m.name);
    if (m.virtual_marker || i < 0 || !std::isfinite(m.after)) continue;
    auto& [sum, n] = sums[r.markers.markers[size_t(i)].group];
    sum += m.after * m.after;
    ++n;
  }
  std::string out = "  RMS per segment group (after, mm):";
  for (const char* g : {"pelvis", "thigh", "shank", "foot", "arm", "trunk"})
    if (sums.count(g)) out += std::string(" ") + g + " " + fixed(1000.0 * std::sqrt(sums[g].first / sums[g].second), 2);
  return out + "\n";
}

void residualSection(std::ostream& out, const ScaleResult& r) {
  const bool multi = r.motion && r.motion->source == MotionFit::Source::Motion;
  out << "pose fit residuals (mm)\n";
  if (multi)
    out << "  before: scaled model with the prior offsets, RMS over the " << r.frames_refit
        << " fitted frames (first alternation)\n"
        << "  after:  calibrated (shared) offsets, markers only as rea_ik tracks them, RMS over the same frames\n";
  else
    out << "  before: scaled model with the prior offsets, pose fitted to the averaged static frame\n"
        << "  after:  calibrated offsets, RMS over " << r.frames_refit << " static frames each fitted\n";
  char line[160];
  std::snprintf(line, sizeof line, "  %-18s %8s %8s\n", "marker", "before", "after");
  out << line;
  for (const MarkerResidual& m : r.residuals) {
    if (m.virtual_marker) continue;
    std::snprintf(line, sizeof line, "  %-18s %8.2f %8.2f\n", m.name.c_str(), 1000 * m.before, 1000 * m.after);
    out << line;
  }
  std::snprintf(line, sizeof line, "  %-18s %8.2f %8.2f\n", "RMS (markers)", 1000 * rms(r.residuals, false, false),
                1000 * rms(r.residuals, true, false));
  out << line << groupLine(r) << "  joint-centre targets of the pose fit (model joint centre vs measured"
      << (multi ? ", RMS over the frames" : "") << "):\n";
  for (const MarkerResidual& m : r.residuals) {
    if (!m.virtual_marker) continue;
    std::snprintf(line, sizeof line, "  %-18s %8.2f\n", m.name.c_str(), 1000 * m.before);
    out << line;
  }
  out << "\n";
}

void plausibilitySection(std::ostream& out, const ScaleConfig& c, const ScaleResult& r) {
  const std::string pct = fixed(100.0 * c.plausible_fraction, 0) + " %";
  out << "plausibility for a " << fixed(c.subject.height_m, 2) << " m subject: lengths against de Leva's (flagged "
      << "beyond +-" << pct << "), widths against twice " << pct << " of the segment the joint closes (m)\n";
  char line[160];
  for (const PlausibilityCheck& p : r.plausibility) {
    if (p.width)
      std::snprintf(line, sizeof line, "  %-16s %9.4f  bound %9.4f%s\n", p.name.c_str(), p.measured, p.generic,
                    p.plausible ? "" : "  IMPLAUSIBLE");
    else
      std::snprintf(line, sizeof line, "  %-16s %9.4f  generic %7.4f %+7.1f %%%s\n", p.name.c_str(), p.measured,
                    p.generic, 100.0 * (p.measured / p.generic - 1.0), p.plausible ? "" : "  IMPLAUSIBLE");
    out << line;
  }
  out << "\n";
}

void placementSection(std::ostream& out, const ScaleConfig& c, const ScaleResult& r) {
  if (c.placement_trial.empty()) return;
  out << "marker placement from " << c.placement_trial << " (" << r.placement_frames
      << " frames averaged); shift of each marker on its segment since " << c.static_trial << " (mm)\n";
  char line[160];
  for (const PlacementShift& p : r.placement_shifts) {
    std::snprintf(line, sizeof line, "  %-18s %-12s %8.1f%s\n", p.name.c_str(), p.body.c_str(), 1000 * p.shift_m,
                  1000 * p.shift_m > c.placement_warn_mm ? "  moved" : "");
    out << line;
  }
  out << "\n";
}

void stillnessLine(std::ostream& out, const ScaleResult& r) {
  double worst = 0.0;
  std::string which;
  for (const auto& [name, v] : r.static_motion_mm)
    if (v > worst) worst = v, which = name;
  out << "static stillness: largest RMS marker motion over the averaged frames " << fixed(worst, 1) << " mm (" << which
      << ")\nsubject heading in the static trial: " << fixed(r.heading_deg, 0)
      << " deg from the configured forward axis (pelvis anterior axis)\n\n";
}

std::string frameList(const std::vector<double>& times) {
  if (times.empty()) return "none";
  std::string out =
      std::to_string(times.size()) + " frames, " + fixed(times.front(), 3) + " - " + fixed(times.back(), 3) + " s";
  if (times.size() > 1)
    out += ", every " + fixed((times.back() - times.front()) / double(times.size() - 1), 3) + " s on average";
  return out;
}

// Every fitted frame's time, ten to a line.
std::string frameTimes(const std::vector<double>& times) {
  std::string out;
  for (size_t k = 0; k < times.size(); ++k)
    out += (k % 10 == 0 && k ? "\n                  " : " ") + fixed(times[k], 3);
  return out;
}

void motionSection(std::ostream& out, const ScaleResult& r) {
  if (!r.motion) return;
  const MotionFit& m = *r.motion;
  out << "motion trial\n  standing search: " << m.standing_note << "\n";
  if (!m.mass_note.empty()) out << "  force-plate mass: " << m.mass_note << "\n";
  if (m.source == MotionFit::Source::Standing) {
    out << "\n";
    return;
  }
  out << "  frames fitted: " << frameList(m.frame_times) << "; " << m.frames_skipped
      << " frames of the span lacked a landmark marker\n"
      << "  frame times (s):" << frameTimes(m.frame_times) << "\n"
      << "  pose/offset alternations: " << m.iterations << ", last largest offset change "
      << fixed(1000.0 * m.last_offset_change_m, 3) << " mm (" << (m.converged ? "converged" : "NOT converged") << ")\n"
      << "  per-frame landmark lengths (m): the median is the value used\n";
  char line[160];
  std::snprintf(line, sizeof line, "  %-16s %9s %9s %9s %8s %7s\n", "name", "median", "q25", "q75", "IQR mm", "frames");
  out << line;
  for (const auto& [name, l] : m.lengths) {
    std::snprintf(line, sizeof line, "  %-16s %9.4f %9.4f %9.4f %8.1f %7d\n", name.c_str(), l.median, l.q25, l.q75,
                  1000.0 * (l.q75 - l.q25), l.frames);
    out << line;
  }
  for (const FunctionalJoint& f : m.functional) {
    out << "  functional " << f.joint << ": hinge of " << f.distal.size() << " markers relative to "
        << f.proximal.size() << " over " << f.frames << " frames; axis-point residual "
        << fixed(1000.0 * f.residual_m, 2) << " mm RMS, singular-value ratio " << fixed(f.hinge_ratio, 3)
        << " (0: a perfect hinge), centre " << fixed(1000.0 * f.axis_offset_m, 1)
        << " mm along the axis from its anchor (knee: the hip centre's foot; ankle: the point nearest the heel-toe "
           "line)\n";
  }
  out << "  marker RMS per segment group with the calibrated offsets (mm, markers only, as rea_ik):";
  for (const auto& [group, v] : m.group_rms) out << " " << group << " " << fixed(1000.0 * v, 2);
  out << "\n\n";
}

void listSection(std::ostream& out, const char* title, const std::vector<std::string>& names) {
  out << title << " (" << names.size() << "):";
  for (const std::string& n : names) out << " " << n;
  out << "\n";
}

}  // namespace

std::string formatReport(const ScaleConfig& c, const ScaleResult& r) {
  std::ostringstream out;
  const bool multi = r.motion && r.motion->source == MotionFit::Source::Motion;
  out << (c.motion ? "rea_scale: calibration from a motion trial\n" : "rea_scale: static calibration\n")
      << "config: " << c.source << "\n";
  if (!c.motion)
    out << "static trial: " << c.static_trial << " (" << r.frames_averaged << " frames averaged)\n";
  else if (!multi)
    out << "motion trial: " << c.motion->markers << ", its standing span " << fixed(r.motion->span_start, 2) << " - "
        << fixed(r.motion->span_end, 2) << " s as the static trial (" << r.frames_averaged << " frames averaged)\n";
  else
    out << "motion trial: " << c.motion->markers << ", multi-frame fit over " << r.frames_refit << " frames ("
        << fixed(r.motion->span_start, 2) << " - " << fixed(r.motion->span_end, 2) << " s)\n";
  out << "lab frame: up " << c.lab.up << ", forward " << c.lab.forward << "\n"
      << "prior marker set: " << c.marker_set << "\n\n";
  subjectSection(out, c, r);
  if (!multi) stillnessLine(out, r);
  motionSection(out, r);
  landmarkSection(out, r);
  lengthSection(out, c, r);
  plausibilitySection(out, c, r);
  placementSection(out, c, r);
  residualSection(out, r);
  listSection(out,
              multi ? "markers moved (offset re-measured over the fitted frames)"
                    : "markers moved (offset re-measured in the static pose)",
              r.moved);
  listSection(out,
              multi ? "markers kept (not in the motion trial: prior offsets)"
                    : "markers kept (not in the static trial: prior offsets)",
              r.kept);
  listSection(out,
              multi ? "trial markers not used (neither landmarks nor in the marker set)"
                    : "static markers not used (neither landmarks nor in the marker set)",
              r.unused_markers);
  if (!r.warnings.empty()) {
    out << "\nwarnings:\n";
    for (const std::string& w : r.warnings) out << "  " << w << "\n";
  }
  return out.str();
}

}  // namespace rea::prep
