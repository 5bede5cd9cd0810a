#include "rea/io/plausibility.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

namespace rea::io {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

bool beyond(double v, double limit) { return std::isinf(v) || std::abs(v) > limit; }

}  // namespace

int maskImplausibleMarkers(MarkerTable& markers, const PlausibleRanges& ranges, const std::string& source,
                           Warnings* warnings) {
  int total = 0;
  for (int m = 0; m < markers.numMarkers(); ++m) {
    int masked = 0, first = -1;
    double first_value = 0;
    for (int f = 0; f < markers.numFrames(); ++f) {
      auto x = markers.frames[f].col(m);
      for (int k = 0; k < 3; ++k) {
        if (!beyond(x[k], ranges.marker_m)) continue;
        if (first < 0) first = f, first_value = x[k];
        x.setConstant(std::nan(""));
        ++masked;
        break;
      }
    }
    total += masked;
    if (masked && warnings)
      warnings->push_back(source + ": marker " + markers.names[m] + ": " + std::to_string(masked) +
                          " frame(s) with a coordinate beyond +-" + num(ranges.marker_m) +
                          " m masked as missing (first: frame " + std::to_string(first + 1) + ", " + num(first_value) +
                          " m; range: trial.plausibility.marker_m)");
  }
  return total;
}

namespace {

/// The first column of `m` beyond `limit` (NaN counts only if !nan_ok), or -1; columns where
/// `checked` is false are skipped (null: all checked).
int firstBeyond(const Eigen::Matrix3Xd& m, double limit, bool nan_ok, int* row,
                const std::vector<bool>* checked = nullptr) {
  for (Eigen::Index s = 0; s < m.cols(); ++s)
    for (int k = 0; k < 3 && (!checked || (*checked)[size_t(s)]); ++k)
      if (beyond(m(k, s), limit) || (!nan_ok && std::isnan(m(k, s)))) {
        *row = k;
        return int(s);
      }
  return -1;
}

// Samples of `load` whose force along `up` is at or above threshold_n (the contact threshold).
std::vector<bool> bearing(const AppliedForce& load, const Eigen::Vector3d& up, double threshold_n) {
  std::vector<bool> out(size_t(load.force.cols()));
  for (Eigen::Index s = 0; s < load.force.cols(); ++s) out[size_t(s)] = up.dot(load.force.col(s)) >= threshold_n;
  return out;
}

void checkLoads(const GroundReactions& loads, const PlausibleRanges& ranges, const std::string& source,
                const Eigen::Vector3d* up, double threshold_n) {
  struct Quantity {
    const char* what;
    const Eigen::Matrix3Xd AppliedForce::*values;
    double limit;
    const char *unit, *key;
    bool nan_ok;
  };
  const Quantity quantities[] = {{"force", &AppliedForce::force, ranges.force_n, "N", "force_n", false},
                                 {"centre of pressure", &AppliedForce::point, ranges.cop_m, "m", "cop_m", true},
                                 {"torque", &AppliedForce::torque, ranges.torque_nm, "N m", "torque_nm", false}};
  for (const AppliedForce& load : loads.forces) {
    const std::vector<bool> loaded = up ? bearing(load, *up, threshold_n) : std::vector<bool>();
    for (const Quantity& q : quantities) {
      int row = 0;
      const bool cop = q.values == &AppliedForce::point;
      const int s = firstBeyond(load.*q.values, q.limit, q.nan_ok, &row, cop && up ? &loaded : nullptr);
      if (s < 0) continue;
      const double t = s < loads.times.size() ? loads.times[s] : std::nan("");
      throw InputError(source + ": sample " + std::to_string(s + 1) + " (t = " + num(t) + " s): load " + load.name +
                       " (" + load.body + ") " + q.what + " " + "xyz"[row] + " = " + num((load.*q.values)(row, s)) +
                       " " + q.unit + ", expected a finite value within +-" + num(q.limit) + " " + q.unit +
                       " (range: trial.plausibility." + q.key + ")" +
                       (cop && up ? "; checked where the vertical force is at least " + num(threshold_n) + " N" : ""));
    }
  }
}

}  // namespace

void checkPlausibleLoads(const GroundReactions& loads, const PlausibleRanges& ranges, const std::string& source) {
  checkLoads(loads, ranges, source, nullptr, 0.0);
}

void checkPlausibleLoads(const GroundReactions& loads, const PlausibleRanges& ranges, const std::string& source,
                         const Eigen::Vector3d& up, double threshold_n) {
  checkLoads(loads, ranges, source, &up, threshold_n);
}

}  // namespace rea::io
