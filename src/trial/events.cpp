#include "rea/trial/events.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "rea/io/format.hpp"

namespace rea::prep {
namespace {

using io::formatNumber;

struct Run {
  int first, last;  // sample indices, inclusive
};

std::vector<Run> loadedRuns(const Eigen::VectorXd& t, const Eigen::VectorXd& f, const EventOptions& o) {
  std::vector<Run> runs;
  for (int s = 0; s < f.size(); ++s) {
    if (!(f[s] > o.threshold_n)) continue;
    if (!runs.empty() && runs.back().last == s - 1)
      runs.back().last = s;
    else
      runs.push_back({s, s});
  }
  const int last = static_cast<int>(f.size()) - 1;
  const double dt = last > 0 ? (t[last] - t[0]) / last : 0.0;
  std::vector<Run> merged;  // bridge short dips (their unloaded duration: samples x dt)
  for (const Run& r : runs) {
    if (!merged.empty() && t[r.first] - t[merged.back().last] - dt <= o.minGap_s + 1e-9) {
      merged.back().last = r.last;
    } else {
      merged.push_back(r);
    }
  }
  // Too-short contacts are noise, unless cut short by the start or end of the data.
  std::vector<Run> kept;
  for (const Run& r : merged) {
    const bool truncated = r.first == 0 || r.last == last;
    if (truncated || t[r.last] - t[r.first] + dt >= o.minContact_s - 1e-9) kept.push_back(r);
  }
  return kept;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// Why a candidate cycle [a, b] is unusable, or "" if it is fine.
std::string cycleProblem(double a, double b, const std::vector<FootEvents>& events, const io::GroundReactions& loads,
                         const CycleRequest& r) {
  const double slack = 1e-4;
  if (a < r.markersStart - slack || b > r.markersEnd + slack) return "outside the marker data";
  if (a < r.forcesStart - slack || b > r.forcesEnd + slack) return "outside the force data";
  if (!r.requireForceData) return "";
  for (std::size_t i = 0; i < events.size(); ++i) {
    // Any load on this body will do (overground: one plate per stance of a foot).
    bool touches = false;
    for (const FootEvents& e : events) {
      if (e.body != events[i].body) continue;
      touches = touches || std::any_of(e.contacts.begin(), e.contacts.end(),
                                       [&](const Contact& k) { return k.end >= a && k.start <= b; });
    }
    if (!touches) return "no force data for " + events[i].body + " contacts in it";
    for (int s = 0; s < loads.numSamples(); ++s) {
      if (loads.times[s] >= a && loads.times[s] <= b && !loads.forces[i].force.col(s).allFinite())
        return "missing force samples for " + events[i].body;
    }
  }
  return "";
}

}  // namespace

std::vector<FootEvents> detectGaitEvents(const io::GroundReactions& loads, const EventOptions& options) {
  std::vector<FootEvents> out;
  const int S = loads.numSamples();
  for (const auto& load : loads.forces) {
    FootEvents e;
    e.body = load.body;
    e.load = load.name;
    const Eigen::VectorXd fy = load.force.row(options.upAxis).transpose();
    for (const Run& r : loadedRuns(loads.times, fy, options)) {
      Contact c{loads.times[r.first], loads.times[r.last], r.first > 0, r.last < S - 1};
      if (c.hasHeelStrike) e.heelStrikes.push_back(c.start);
      if (c.hasToeOff) e.toeOffs.push_back(c.end);
      e.contacts.push_back(c);
    }
    out.push_back(std::move(e));
  }
  return out;
}

bool footMatches(const std::string& body, const std::string& foot) {
  const std::string b = lower(body), f = lower(foot);
  if (f == "first") return true;
  if (f == "right") return endsWith(b, "_r") || b.find("right") != std::string::npos;
  if (f == "left") return endsWith(b, "_l") || b.find("left") != std::string::npos;
  return b == f;
}

Window selectGaitCycle(const std::vector<FootEvents>& events, const io::GroundReactions& loads,
                       const CycleRequest& request) {
  bool any = false;
  Window best;
  std::string rejected;
  std::vector<std::string> done;  // bodies whose loads were pooled already
  for (const FootEvents& e : events) {
    if (!footMatches(e.body, request.foot)) continue;
    any = true;
    if (std::find(done.begin(), done.end(), e.body) != done.end()) continue;
    done.push_back(e.body);
    // Heel strikes of every load on this body: several plates may each see one stance.
    std::vector<double> strikes;
    for (const FootEvents& o : events)
      if (o.body == e.body) strikes.insert(strikes.end(), o.heelStrikes.begin(), o.heelStrikes.end());
    std::sort(strikes.begin(), strikes.end());
    for (std::size_t k = 0; k + 1 < strikes.size(); ++k) {
      const double a = strikes[k], b = strikes[k + 1];
      const std::string problem = cycleProblem(a, b, events, loads, request);
      if (!problem.empty()) {
        if (rejected.size() < 400) rejected += "; " + formatNumber(a) + "-" + formatNumber(b) + " s: " + problem;
        continue;
      }
      if (best.description.empty() || a < best.start) {
        best = {a, b, request.foot + " gait cycle " + formatNumber(a) + "-" + formatNumber(b) + " s (" + e.body + ")"};
      }
      break;  // the first usable cycle of this foot
    }
  }
  if (!any) throw io::InputError("gait cycle: no load acts on a foot matching '" + request.foot + "'");
  if (best.description.empty()) {
    throw io::InputError("gait cycle: no complete " + request.foot +
                         " cycle (heel strike to next heel strike of the same foot)" +
                         (rejected.empty() ? std::string(": fewer than two heel strikes") : " usable" + rejected));
  }
  return best;
}

}  // namespace rea::prep
