#include "rea/elim/marker_weighting.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>

#include <Eigen/SVD>

#include "rea/io/error.hpp"
#include "rea/trial/events.hpp"

namespace rea::elim {

namespace {

bool contains(const std::string& s, const char* part) { return s.find(part) != std::string::npos; }

bool endsWith(const std::string& s, const char* tail) {
  const std::string t(tail);
  return s.size() >= t.size() && s.compare(s.size() - t.size(), t.size(), t) == 0;
}

/// Head markers as labs name them (lower case): R.Temple, Top.Head, LFHD/RBHD (Plug-in-Gait),
/// FHEAD, vertex.
bool headName(const std::string& name) {
  return contains(name, "head") || contains(name, "temple") || contains(name, "vertex") || endsWith(name, "fhd") ||
         endsWith(name, "bhd");
}

bool lowerBody(const std::string& group) {
  return group == "pelvis" || group == "thigh" || group == "shank" || group == "foot";
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

std::vector<Vec3<double>> offsetsOf(const std::vector<const TrackedMarker*>& markers) {
  std::vector<Vec3<double>> out;
  for (const TrackedMarker* m : markers) out.push_back(m->offset);
  return out;
}

/// Under Mod 1, zero-weight markers of `body` promoted until its weighted markers spread.
void promoteOnBody(std::vector<TrackedMarker>& markers, int body, double fraction,
                   std::vector<WeightPromotion>& promotions) {
  std::vector<const TrackedMarker*> weighted;
  std::vector<TrackedMarker*> spare;
  double largest = 0.0;
  for (TrackedMarker& m : markers) {
    if (m.body != body) continue;
    if (m.mod1_weight > 0.0)
      weighted.push_back(&m), largest = std::max(largest, m.mod1_weight);
    else if (m.weight_source != "marker")
      spare.push_back(&m);  // an explicit 0 stays 0
  }
  while (!weighted.empty() && lateralSpread(offsetsOf(weighted)) < kMinSpread && !spare.empty()) {
    auto best = spare.begin();
    double best_spread = -1.0;
    for (auto it = spare.begin(); it != spare.end(); ++it) {
      std::vector<Vec3<double>> pts = offsetsOf(weighted);
      pts.push_back((*it)->offset);
      const double s = lateralSpread(pts);
      if (s > best_spread) best_spread = s, best = it;
    }
    TrackedMarker& m = **best;
    promotions.push_back({m.name, m.link, m.mod1_weight, fraction * largest});
    m.mod1_weight = fraction * largest;
    m.weight_source = "promoted";
    weighted.push_back(&m);
    spare.erase(best);
  }
}

/// A foot marker's side from its body's name (calcn_r, foot_left, ...): "right", "left" or "".
std::string sideOf(const std::string& link) {
  if (prep::footMatches(link, "right")) return "right";
  if (prep::footMatches(link, "left")) return "left";
  return "";
}

}  // namespace

std::string markerRole(const model::MarkerDef& def) {
  // Case-blind: labs write R.Toe, RTOE, r_toe alike (Plug-in-Gait's RTOE would otherwise be
  // weighted as a hindfoot marker).
  std::string name = def.name;
  std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (def.group == "foot") return contains(name, "toe") ? "toe" : "hindfoot";
  if (def.group == "trunk" && (contains(name, "acrom") || contains(name, "sho"))) return "shoulder";
  if (def.group == "trunk" && headName(name)) return "head";
  return def.group;
}

double MarkerWeighting::weightOf(const model::MarkerDef& def, bool mod1) const {
  for (const auto& [name, w] : markers)
    if (name == def.name) return w;
  if (!mod1) return lowerBody(def.group) ? original_lower_body : original_upper_body;
  const std::string role = markerRole(def);
  for (const auto& [name, w] : roles)
    if (name == role) return w;
  return 1.0;
}

double lateralSpread(const std::vector<Vec3<double>>& points) {
  if (points.size() < 3) return 0.0;
  Eigen::Matrix3Xd X(3, points.size());
  for (size_t k = 0; k < points.size(); ++k) X.col(k) = points[k];
  X.colwise() -= X.rowwise().mean();
  const Eigen::JacobiSVD<Eigen::Matrix3Xd> svd(X);
  return svd.singularValues()[1] / std::sqrt(double(points.size()));
}

BoundMarkers bindMarkers(const model::Model& model, const model::MarkerSet& set,
                         const std::vector<std::string>& trial_names, const MarkerWeighting& weighting, bool mod1) {
  BoundMarkers out;
  for (const model::MarkerDef& def : set.markers) {
    if (def.static_only) continue;
    const auto it = std::find(trial_names.begin(), trial_names.end(), def.name);
    if (it == trial_names.end()) continue;
    const model::LinkFrame& link = model.link(def.body);
    TrackedMarker m;
    m.name = def.name;
    m.group = def.group;
    m.role = markerRole(def);
    m.column = int(it - trial_names.begin());
    m.body = link.body;
    m.link = def.body;
    m.offset = link.pose_in_body.R * def.offset + link.pose_in_body.p;
    m.mod1_weight = weighting.weightOf(def, true);
    const bool overridden = std::any_of(weighting.markers.begin(), weighting.markers.end(),
                                        [&](const auto& o) { return o.first == def.name; });
    m.weight_source = overridden ? "marker" : (mod1 ? "role" : "original");
    m.weight = weighting.weightOf(def, mod1);
    if (!(m.weight >= 0.0) || !std::isfinite(m.weight) || !(m.mod1_weight >= 0.0) || !std::isfinite(m.mod1_weight))
      throw model::ModelError(set.source + ": marker '" + def.name + "': weight must be >= 0");
    out.markers.push_back(m);
  }
  if (out.markers.empty())
    throw io::InputError(set.source + ": none of the marker set's " + std::to_string(set.markers.size()) +
                         " markers is in the trial (the trial has " + std::to_string(trial_names.size()) + " markers" +
                         (trial_names.empty() ? "" : ", e.g. '" + trial_names[0] + "'") +
                         "): the marker set must name the trial's markers");
  std::map<int, bool> bodies;
  for (const TrackedMarker& m : out.markers) bodies[m.body] = true;
  for (const auto& [body, unused] : bodies)
    promoteOnBody(out.markers, body, weighting.promoted_fraction, out.promotions);
  for (const WeightPromotion& p : out.promotions)
    out.warnings.push_back("Mod 1: marker '" + p.marker + "' on " + p.link + " weighted " + fmt(p.to) + " instead of " +
                           fmt(p.from) +
                           " (its body's other weighted markers are collinear or fewer than three, and "
                           "would leave the body free to roll about them)");
  if (mod1)
    for (TrackedMarker& m : out.markers) m.weight = m.mod1_weight;
  for (TrackedMarker& m : out.markers) m.hindfoot = m.group == "foot" && m.mod1_weight > 0.0;
  return out;
}

std::vector<std::pair<std::string, std::vector<std::string>>> hindfootClusters(
    const std::vector<TrackedMarker>& markers) {
  std::vector<std::pair<std::string, std::vector<std::string>>> out;
  for (const char* side : {"right", "left"}) {
    std::vector<std::string> names;
    for (const TrackedMarker& m : markers)
      if (m.hindfoot && sideOf(m.link) == side) names.push_back(m.name);
    if (!names.empty()) out.emplace_back(std::string(side) + "_hindfoot", names);
  }
  return out;
}

}  // namespace rea::elim
