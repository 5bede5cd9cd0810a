// window: auto — the longest gait cycle or span in which every stance is measured by a load.
#include "rea/trial/trial.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "rea/io/format.hpp"

namespace rea::prep {
namespace {

using io::formatNumber;

constexpr double kOverlap = 0.03;  // s: a stance must reach this far into a window to count
constexpr double kSnap = 0.15;     // s: a plate event this near a stance's end is that end
constexpr double kSlack = 1e-4;    // s: rounded time columns
// The most of a cycle a foot may stand unmeasured for `auto` to still pick it when no cycle is
// measured throughout (the shared trials: 16-19 %); beyond it the estimate would be the motion.
constexpr double kMaxUnmeasuredShare = 0.35;

std::string range(double a, double b) { return formatNumber(a, "%.3f") + "-" + formatNumber(b, "%.3f") + " s"; }

// The plate's event (of a load on the stance's body) within kSnap of `marker_time`, when a load
// measures the stance: plates time contact to the sample, markers to ~50 ms.
double snapped(const Stance& s, const std::vector<FootEvents>& events, double marker_time, bool heel_strike) {
  if (!s.measured) return marker_time;
  double best = marker_time, gap = kSnap;
  for (const FootEvents& e : events) {
    if (e.body != s.body) continue;
    for (double t : heel_strike ? e.heelStrikes : e.toeOffs)
      if (std::abs(t - marker_time) < gap) gap = std::abs(t - marker_time), best = t;
  }
  return best;
}

/// Seconds of [a, b] in which some foot stands unmeasured.
double unmeasuredTime(const std::vector<Stance>& stances, double a, double b) {
  double total = 0.0;
  for (const Stance& s : stances)
    if (!s.measured) total += std::max(0.0, std::min(b, s.end) - std::max(a, s.start));
  return total;
}

const Stance* unmeasuredIn(const std::vector<Stance>& stances, double a, double b) {
  for (const Stance& s : stances)
    if (!s.measured && s.end > a + kOverlap && s.start < b - kOverlap) return &s;
  return nullptr;
}

std::string stanceList(const std::vector<Stance>& stances) {
  std::string out;
  for (const Stance& s : stances)
    out += (out.empty() ? "" : ", ") + s.body + " " + range(s.start, s.end) + (s.measured ? "" : " (unmeasured)");
  return out.empty() ? "none" : out;
}

bool inside(double a, double b, const AutoWindowRequest& r) { return a >= r.start - kSlack && b <= r.end + kSlack; }

Window autoCycle(const std::vector<Stance>& stances, const std::vector<FootEvents>& events,
                 const AutoWindowRequest& r) {
  const std::string side = r.foot == "any" ? "first" : r.foot;
  Window best, fallback;
  int usable = 0, partly = 0;
  double fallback_share = kMaxUnmeasuredShare;
  std::string rejected, fallback_why;
  for (size_t i = 0; i < stances.size(); ++i) {
    const Stance& s = stances[i];
    if (s.from_start || !footMatches(s.body, side)) continue;
    const auto next = std::find_if(stances.begin() + long(i) + 1, stances.end(),
                                   [&](const Stance& o) { return o.body == s.body && !o.from_start; });
    if (next == stances.end()) continue;
    const double a = snapped(s, events, s.start, true), b = snapped(*next, events, next->start, true);
    const std::string cycle = s.body + " " + range(a, b);
    if (!inside(a, b, r)) {
      rejected += "; " + cycle + ": outside the marker and force data " + range(r.start, r.end);
    } else if (const Stance* u = unmeasuredIn(stances, a, b)) {
      const std::string why = u->body + " stance " + range(u->start, u->end) + " unmeasured";
      rejected += "; " + cycle + ": " + why;
      // The cycle whose unmeasured share is least (the longer where equal), for the fallback.
      const double share = unmeasuredTime(stances, a, b) / (b - a);
      ++partly;
      if (share < fallback_share - 1e-9 || (share < fallback_share + 1e-9 && b - a > fallback.end - fallback.start)) {
        fallback_share = share;
        fallback = {a, b, "auto: " + s.body + " gait cycle " + range(a, b) + " (heel strike to heel strike)"};
        fallback_why = why;
      }
    } else {
      ++usable;
      if (b - a > best.end - best.start)
        best = {a, b, "auto: " + s.body + " gait cycle " + range(a, b) + " (heel strike to heel strike)"};
    }
  }
  if (usable == 0 && fallback.end > fallback.start) {
    // No cycle is measured throughout (a foot beside the plates, a staircase's unmeasured step):
    // the one least unmeasured, whose missing load the REA estimates (Eq. 1e), said in words.
    char share[32];
    std::snprintf(share, sizeof share, "%.0f %%", 100.0 * fallback_share);
    fallback.description +=
        ": no gait cycle has every stance measured by a load, and in this one, the least "
        "unmeasured of " +
        std::to_string(partly) + " (" + share + " of it), " + fallback_why +
        " (the REA estimates that load: rea.unmeasured_stance)";
    fallback.fallback = true;
    return fallback;
  }
  if (usable == 0)
    throw io::InputError(
        "auto: no " + r.foot + " gait cycle in which every stance is measured by a load" +
        (rejected.empty() ? ": no two heel strikes of one foot among the marker stances (" + stanceList(stances) + ")"
                          : "; candidates: " + rejected.substr(2)));
  best.description += ", the longest of " + std::to_string(usable) + " in which every stance is measured by a load";
  return best;
}

struct Bound {
  double t;
  std::string what;
};

std::vector<Bound> spanBounds(const std::vector<Stance>& stances, const std::vector<FootEvents>& events,
                              const AutoWindowRequest& r) {
  std::vector<Bound> out = {{r.start, "the start of the data"}, {r.end, "the end of the data"}};
  for (const Stance& s : stances) {
    if (!s.from_start) out.push_back({snapped(s, events, s.start, true), s.body + " heel strike"});
    if (!s.to_end) out.push_back({snapped(s, events, s.end, false), s.body + " toe-off"});
  }
  out.erase(std::remove_if(out.begin(), out.end(), [&](const Bound& b) { return !inside(b.t, b.t, r); }), out.end());
  std::sort(out.begin(), out.end(), [](const Bound& a, const Bound& b) { return a.t < b.t; });
  return out;
}

Window autoSpan(const std::vector<Stance>& stances, const std::vector<FootEvents>& events, const AutoWindowRequest& r) {
  const std::vector<Bound> bounds = spanBounds(stances, events, r);
  Window best;
  for (size_t i = 0; i < bounds.size(); ++i)
    for (size_t j = bounds.size(); j-- > i + 1;) {
      const double a = bounds[i].t, b = bounds[j].t;
      if (b - a <= best.end - best.start) break;  // shorter ones follow
      if (unmeasuredIn(stances, a, b)) continue;
      best = {a, b,
              "auto: span " + range(a, b) + " from " + bounds[i].what + " to " + bounds[j].what +
                  ", the longest between gait events in which every stance is measured by a load"};
      break;
    }
  if (best.end - best.start <= 0)
    throw io::InputError("auto: no span between gait events in which every stance is measured by a load; stances: " +
                         stanceList(stances));
  if (best.end - best.start > r.max_span_s + kSlack) {  // single shooting drifts with the window's square
    best.end = best.start + r.max_span_s;
    best.description += "; cut to its first " + formatNumber(r.max_span_s, "%.3f") + " s (max_s)";
  }
  return best;
}

}  // namespace

Window autoWindow(const std::vector<Stance>& stances, const std::vector<FootEvents>& events,
                  const AutoWindowRequest& request) {
  return request.span ? autoSpan(stances, events, request) : autoCycle(stances, events, request);
}

}  // namespace rea::prep
