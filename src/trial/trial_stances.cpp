#include "rea/trial/trial_stances.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rea::prep {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kGroundWindow = 2.0;  // s either side: a belt keeps its speed that long
constexpr double kGroundBlock = 0.5;   // s between ground-velocity estimates
constexpr int kMaxModeSamples = 300;   // per estimate (quadratic search)
constexpr double kHoverHeight = 0.05;  // m: lower than any stair step
constexpr double kHoverGap = 1.0;      // s
constexpr double kHoverLength = 0.15;  // s: a hover is brief; a treadmill's side platform is not

// Central difference (one-sided at the ends); NaN when a neighbour is missing.
Eigen::Vector3d velocity(const io::MarkerTable& m, int c, int f) {
  const int a = std::max(0, f - 1), b = std::min(m.numFrames() - 1, f + 1);
  if (a == b || m.missing(a, c) || m.missing(b, c)) return Eigen::Vector3d::Constant(kNaN);
  return (m.frames[b].col(c) - m.frames[a].col(c)) / (m.times[b] - m.times[a]);
}

// The foot's lowest present marker at frame f, or -1.
int lowestColumn(const io::MarkerTable& m, const FootTrack& foot, int f) {
  int best = -1;
  for (int c : foot.columns)
    if (!m.missing(f, c) && (best < 0 || m.frames[f](1, c) < m.frames[f](1, best))) best = c;
  return best;
}

struct GroundSample {
  double t, vx, vz;
};

// Lowest-marker samples that are vertically still: stances, plus a few swing turning points.
std::vector<GroundSample> stillSamples(const io::MarkerTable& m, const std::vector<FootTrack>& feet,
                                       const StanceOptions& o) {
  std::vector<GroundSample> out;
  for (const FootTrack& foot : feet)
    for (int f = 0; f < m.numFrames(); ++f) {
      const int c = lowestColumn(m, foot, f);
      if (c < 0) continue;
      const Eigen::Vector3d v = velocity(m, c, f);
      if (v.allFinite() && std::abs(v.y()) < o.still_vertical_mps) out.push_back({m.times[f], v.x(), v.z()});
    }
  std::sort(out.begin(), out.end(), [](const GroundSample& a, const GroundSample& b) { return a.t < b.t; });
  return out;
}

// The mean of the largest cluster (radius r) of the samples' horizontal velocities: stance
// samples share the ground's velocity, swing turning points scatter.
Eigen::Vector2d velocityMode(const std::vector<GroundSample>& s, double r) {
  if (s.empty()) return Eigen::Vector2d::Zero();
  const size_t step = std::max<size_t>(1, s.size() / kMaxModeSamples);
  size_t best = 0;
  int best_count = -1;
  for (size_t i = 0; i < s.size(); i += step) {
    int count = 0;
    for (size_t j = 0; j < s.size(); j += step) count += std::hypot(s[i].vx - s[j].vx, s[i].vz - s[j].vz) < r;
    if (count > best_count) best_count = count, best = i;
  }
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int n = 0;
  for (size_t j = 0; j < s.size(); j += step)
    if (std::hypot(s[best].vx - s[j].vx, s[best].vz - s[j].vz) < r) sum += Eigen::Vector2d(s[j].vx, s[j].vz), ++n;
  return sum / std::max(1, n);
}

// Ground velocity at each frame: the mode of the still samples within +-kGroundWindow, one
// estimate per kGroundBlock.
std::vector<Eigen::Vector2d> groundVelocity(const io::MarkerTable& m, const std::vector<FootTrack>& feet,
                                            const StanceOptions& o) {
  const std::vector<GroundSample> still = stillSamples(m, feet, o);
  const double t0 = m.times[0];
  const int blocks = int((m.times[m.numFrames() - 1] - t0) / kGroundBlock) + 1;
  std::vector<Eigen::Vector2d> per_block;
  for (int b = 0; b < blocks; ++b) {
    const double centre = t0 + (b + 0.5) * kGroundBlock;
    std::vector<GroundSample> near;
    for (const GroundSample& g : still)
      if (std::abs(g.t - centre) <= kGroundWindow) near.push_back(g);
    per_block.push_back(velocityMode(near.empty() ? still : near, o.ground_speed_mps));
  }
  std::vector<Eigen::Vector2d> out;
  for (int f = 0; f < m.numFrames(); ++f)
    out.push_back(per_block[std::clamp(int((m.times[f] - t0) / kGroundBlock), 0, blocks - 1)]);
  return out;
}

bool atRest(const io::MarkerTable& m, const FootTrack& foot, int f, const Eigen::Vector2d& ground,
            const StanceOptions& o) {
  const int c = lowestColumn(m, foot, f);
  if (c < 0) return false;
  const Eigen::Vector3d v = velocity(m, c, f);
  return v.allFinite() && std::abs(v.y()) < o.still_vertical_mps &&
         std::hypot(v.x() - ground.x(), v.z() - ground.y()) < o.ground_speed_mps;
}

struct Run {
  int first, last;
};

std::vector<Run> cores(const io::MarkerTable& m, const FootTrack& foot, const std::vector<Eigen::Vector2d>& ground,
                       const StanceOptions& o) {
  std::vector<Run> out;
  int start = -1;
  for (int f = 0; f <= m.numFrames(); ++f) {
    const bool on = f < m.numFrames() && atRest(m, foot, f, ground[f], o);
    if (on && start < 0) start = f;
    if (!on && start >= 0) {
      if (m.times[f - 1] - m.times[start] >= o.min_core_s - 1e-9) out.push_back({start, f - 1});
      start = -1;
    }
  }
  return out;
}

// Each marker's lowest height in the core: its rest height on this floor.
std::vector<double> restHeights(const io::MarkerTable& m, const FootTrack& foot, const Run& core) {
  std::vector<double> rest(foot.columns.size(), kNaN);
  for (int f = core.first; f <= core.last; ++f)
    for (size_t k = 0; k < foot.columns.size(); ++k) {
      const int c = foot.columns[k];
      if (!m.missing(f, c) && !(m.frames[f](1, c) >= rest[k])) rest[k] = m.frames[f](1, c);
    }
  return rest;
}

bool nearRest(const io::MarkerTable& m, const FootTrack& foot, const std::vector<double>& rest, int f,
              const Eigen::Vector2d& ground, const StanceOptions& o) {
  for (size_t k = 0; k < foot.columns.size(); ++k) {
    const int c = foot.columns[k];
    if (std::isnan(rest[k]) || m.missing(f, c)) continue;
    const double dh = m.frames[f](1, c) - rest[k];
    const Eigen::Vector3d v = velocity(m, c, f);
    if (dh < o.edge_above_m && -dh < o.edge_below_m && std::abs(v.y()) < o.edge_vertical_mps &&
        std::hypot(v.x() - ground.x(), v.z() - ground.y()) < o.edge_speed_mps)
      return true;
  }
  return false;
}

double lowestIn(const io::MarkerTable& m, const FootTrack& foot, const Run& r) {
  double low = std::numeric_limits<double>::infinity();
  for (int f = r.first; f <= r.last; ++f) {
    const int c = lowestColumn(m, foot, f);
    if (c >= 0) low = std::min(low, m.frames[f](1, c));
  }
  return low;
}

// A brief core a little above another of the same foot close in time is the foot hovering over
// its floor (a shuffle), not a stance on a step: no step is only centimetres high. Long rests
// stay (a treadmill's side platform is 3 cm above its belts).
std::vector<Run> withoutHovers(const io::MarkerTable& m, const FootTrack& foot, const std::vector<Run>& all,
                               const StanceOptions& o) {
  std::vector<double> floor;
  for (const Run& r : all) floor.push_back(lowestIn(m, foot, r));
  std::vector<Run> out;
  for (size_t i = 0; i < all.size(); ++i) {
    bool hover = false;
    for (size_t j = 0; j < all.size() && !hover; ++j) {
      const double gap =
          std::max(m.times[all[i].first] - m.times[all[j].last], m.times[all[j].first] - m.times[all[i].last]);
      const double above = floor[i] - floor[j];
      const bool brief = m.times[all[i].last] - m.times[all[i].first] < kHoverLength;
      hover = j != i && brief && gap < kHoverGap && above > o.edge_above_m && above < kHoverHeight;
    }
    if (!hover) out.push_back(all[i]);
  }
  return out;
}

std::vector<Stance> footStances(const io::MarkerTable& m, const FootTrack& foot,
                                const std::vector<Eigen::Vector2d>& ground, const StanceOptions& o) {
  std::vector<Run> grown;
  for (const Run& core : withoutHovers(m, foot, cores(m, foot, ground, o), o)) {
    const std::vector<double> rest = restHeights(m, foot, core);
    Run r = core;
    while (r.first > 0 && nearRest(m, foot, rest, r.first - 1, ground[r.first - 1], o)) --r.first;
    while (r.last + 1 < m.numFrames() && nearRest(m, foot, rest, r.last + 1, ground[r.last + 1], o)) ++r.last;
    if (!grown.empty() && r.first <= grown.back().last + 1)
      grown.back().last = std::max(grown.back().last, r.last);
    else
      grown.push_back(r);
  }
  std::vector<Stance> out;
  const int last = m.numFrames() - 1;
  for (const Run& r : grown) {
    Stance s;
    s.body = foot.body;
    s.start = m.times[r.first];
    s.end = m.times[r.last];
    s.from_start = r.first == 0;
    s.to_end = r.last == last;
    if (!s.from_start && !s.to_end && s.end - s.start < o.min_stance_s - 1e-9) continue;
    s.floor_height = lowestIn(m, foot, r);
    const Eigen::Vector2d g = ground[(r.first + r.last) / 2];
    s.ground_vx = g.x();
    s.ground_vz = g.y();
    out.push_back(s);
  }
  return out;
}

}  // namespace

std::vector<FootTrack> bindFeet(const FootMarkers& feet, const io::MarkerTable& markers) {
  std::vector<FootTrack> out;
  for (const auto& [body, names] : feet) {
    FootTrack foot{body, {}};
    for (const std::string& n : names)
      if (const int c = markers.markerIndex(n); c >= 0) foot.columns.push_back(c);
    if (!foot.columns.empty()) out.push_back(foot);
  }
  return out;
}

std::vector<Stance> detectStances(const io::MarkerTable& m, const std::vector<FootTrack>& feet,
                                  const StanceOptions& o) {
  std::vector<Stance> out;
  if (m.numFrames() < 3 || feet.empty()) return out;
  const std::vector<Eigen::Vector2d> ground = groundVelocity(m, feet, o);
  for (const FootTrack& foot : feet) {
    const std::vector<Stance> one = footStances(m, foot, ground, o);
    out.insert(out.end(), one.begin(), one.end());
  }
  return out;
}

void measureStances(std::vector<Stance>& stances, const io::GroundReactions& loads, const LoadedFlags& loaded) {
  for (Stance& s : stances) {
    int inside = 0, on = 0;
    for (int k = 0; k < loads.numSamples(); ++k) {
      if (loads.times[k] < s.start - 1e-9 || loads.times[k] > s.end + 1e-9) continue;
      ++inside;
      for (size_t i = 0; i < loads.forces.size() && i < loaded.size(); ++i)
        if (loads.forces[i].body == s.body && loaded[i][k]) {
          ++on;
          break;
        }
    }
    s.coverage = inside ? double(on) / inside : 0.0;
    s.measured = s.coverage >= 0.5;
  }
}

}  // namespace rea::prep
