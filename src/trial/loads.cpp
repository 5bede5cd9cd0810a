#include "rea/trial/loads.hpp"

#include "rea/trial/filter.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "rea/io/format.hpp"

namespace rea::prep {
namespace {

using io::formatNumber;

constexpr double kTimeSlack = 1e-4;  // s; time columns are often rounded to 0.1 ms

// Index i with from[i] <= t <= from[i + 1] (clamped to the ends).
Eigen::Index bracket(const Eigen::VectorXd& from, double t) {
  const double* begin = from.data();
  const double* it = std::upper_bound(begin, begin + from.size(), t);
  const Eigen::Index i = static_cast<Eigen::Index>(it - begin) - 1;
  return std::clamp<Eigen::Index>(i, 0, from.size() - 2);
}

double maxStep(const Eigen::VectorXd& t) {
  double step = 0;
  for (Eigen::Index i = 1; i < t.size(); ++i) step = std::max(step, t[i] - t[i - 1]);
  return step;
}

}  // namespace

LoadedFlags loadedSamples(const io::GroundReactions& loads, double threshold_n, int up_axis) {
  LoadedFlags out;
  for (const auto& load : loads.forces) {
    std::vector<bool> flags(loads.numSamples());
    for (int s = 0; s < loads.numSamples(); ++s) flags[s] = load.force(up_axis, s) > threshold_n;
    out.push_back(std::move(flags));
  }
  return out;
}

void freeMomentsAtCop(io::GroundReactions& loads, const LoadedFlags& loaded, const std::string& file,
                      Warnings* warnings) {
  constexpr double kMinHorizontalRms = 2.0, kMatch = 0.1;
  for (std::size_t i = 0; i < loads.forces.size(); ++i) {
    io::AppliedForce& load = loads.forces[i];
    double torque2 = 0.0, mismatch2 = 0.0;
    int count = 0;
    for (int s = 0; s < loads.numSamples(); ++s) {
      if (!loaded[i][s] || !load.point.col(s).allFinite() || !load.torque.col(s).allFinite()) continue;
      const Eigen::Vector3d m = Eigen::Vector3d(load.point.col(s)).cross(Eigen::Vector3d(load.force.col(s)));
      const Eigen::Vector3d t = load.torque.col(s);
      torque2 += t.x() * t.x() + t.z() * t.z();
      mismatch2 += std::pow(t.x() - m.x(), 2) + std::pow(t.z() - m.z(), 2);
      ++count;
    }
    if (count == 0) continue;
    const double rms = std::sqrt(torque2 / count), ratio = std::sqrt(mismatch2 / std::max(torque2, 1e-300));
    if (rms <= kMinHorizontalRms) continue;
    char line[400];
    if (ratio < kMatch) {
      for (int s = 0; s < loads.numSamples(); ++s)
        if (load.point.col(s).allFinite())
          load.torque.col(s) -= Eigen::Vector3d(load.point.col(s)).cross(Eigen::Vector3d(load.force.col(s)));
      std::snprintf(line, sizeof line,
                    "%s: load %s's torque columns hold the moment about the lab origin, not the free moment at "
                    "the centre of pressure (their horizontal components, %.1f N m RMS, equal those of p x f to "
                    "%.1f %%): converted to torque - p x f",
                    file.c_str(), load.name.c_str(), rms, 100.0 * ratio);
    } else {
      std::snprintf(line, sizeof line,
                    "%s: load %s's torque has horizontal components of %.1f N m RMS over its loaded samples; a "
                    "free moment at the centre of pressure has none (check the torque columns' convention)",
                    file.c_str(), load.name.c_str(), rms);
    }
    if (warnings) warnings->push_back(line);
  }
}

void maskUnloaded(io::GroundReactions& loads, const LoadedFlags& loaded, Warnings* warnings) {
  const int S = loads.numSamples();
  for (std::size_t i = 0; i < loads.forces.size(); ++i) {
    io::AppliedForce& load = loads.forces[i];
    auto valid = [&](int s) { return loaded[i][s] && load.point.col(s).allFinite(); };
    int first = 0;
    while (first < S && !valid(first)) ++first;
    if (first == S) {
      if (warnings && S > 0)
        warnings->push_back("load " + load.name + " (" + load.body +
                            ") is never loaded: force zero, COP set to the origin");
    }
    Eigen::Vector3d held = first < S ? Eigen::Vector3d(load.point.col(first)) : Eigen::Vector3d::Zero();
    for (int s = 0; s < S; ++s) {
      if (!loaded[i][s]) {
        load.force.col(s).setZero();
        load.torque.col(s).setZero();
      }
      if (valid(s))
        held = load.point.col(s);
      else
        load.point.col(s) = held;
      if (!load.force.col(s).allFinite()) load.force.col(s).setZero();
      if (!load.torque.col(s).allFinite()) load.torque.col(s).setZero();
    }
  }
}

Eigen::Matrix3Xd interpolateColumns(const Eigen::VectorXd& from, const Eigen::Matrix3Xd& values,
                                    const Eigen::VectorXd& to) {
  Eigen::Matrix3Xd out(3, to.size());
  if (from.size() == 1) {
    out.colwise() = values.col(0);
    return out;
  }
  for (Eigen::Index j = 0; j < to.size(); ++j) {
    const Eigen::Index i = bracket(from, to[j]);
    const double span = from[i + 1] - from[i];
    const double w = std::clamp(span > 0 ? (to[j] - from[i]) / span : 0.0, 0.0, 1.0);
    out.col(j) = (1 - w) * values.col(i) + w * values.col(i + 1);
  }
  return out;
}

io::GroundReactions resampleGroundReactions(const io::GroundReactions& loads, const Eigen::VectorXd& times,
                                            double filtered_below_hz, Warnings* warnings) {
  const int S = loads.numSamples();
  if (S == 0) throw io::InputError("resampling ground reactions: no force samples");
  if (times.size() == 0) return io::GroundReactions{times, {}};
  const double t0 = loads.times[0], t1 = loads.times[S - 1];
  if (times.minCoeff() < t0 - kTimeSlack || times.maxCoeff() > t1 + kTimeSlack) {
    throw io::InputError("resampling ground reactions: the new time grid " + formatNumber(times.minCoeff(), "%g") +
                         " .. " + formatNumber(times.maxCoeff(), "%g") + " s extends beyond the force data " +
                         formatNumber(t0, "%g") + " .. " + formatNumber(t1, "%g") + " s");
  }
  io::GroundReactions source = loads;
  const double newStep = maxStep(times), oldStep = maxStep(loads.times);
  if (times.size() > 1 && newStep > oldStep * 1.0001 && S > 1) {
    const double nyquist = 0.5 / newStep;
    if (!(filtered_below_hz > 0 && filtered_below_hz < nyquist)) {
      // Half the new Nyquist, 8th order: content near Nyquist is attenuated ~200-fold.
      const double cutoff = 0.5 * nyquist;
      try {
        filterGroundReactions(source, 8, cutoff);
      } catch (const std::invalid_argument& e) {
        throw io::InputError(std::string("resampling ground reactions: ") + e.what());
      }
      if (warnings)
        warnings->push_back("ground reactions low-passed at " + formatNumber(cutoff, "%g") +
                            " Hz before resampling to a grid with Nyquist frequency " + formatNumber(nyquist, "%g") +
                            " Hz (prevents aliasing)");
    }
  }
  io::GroundReactions out;
  out.times = times;
  for (const auto& load : source.forces) {
    io::AppliedForce r = load;
    r.force = interpolateColumns(source.times, load.force, times);
    r.point = interpolateColumns(source.times, load.point, times);
    r.torque = interpolateColumns(source.times, load.torque, times);
    out.forces.push_back(std::move(r));
  }
  return out;
}

LoadedFlags resampleLoaded(const LoadedFlags& loaded, const Eigen::VectorXd& from, const Eigen::VectorXd& to) {
  LoadedFlags out;
  for (const auto& flags : loaded) {
    std::vector<bool> r(to.size());
    for (Eigen::Index j = 0; j < to.size(); ++j) {
      if (from.size() == 1) {
        r[j] = flags[0];
        continue;
      }
      const Eigen::Index i = bracket(from, to[j]);
      const double w = (to[j] - from[i]) / (from[i + 1] - from[i]);
      r[j] = w <= 0 ? flags[i] : w >= 1 ? flags[i + 1] : (flags[i] || flags[i + 1]);
    }
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace rea::prep
