#include "rea/trial/filter.hpp"

#include <array>
#include <cmath>
#include <complex>
#include <stdexcept>

#include "rea/io/format.hpp"

namespace rea::prep {
namespace {

using io::formatNumber;

constexpr double kPi = 3.14159265358979323846;

void checkCutoff(double cutoff_hz, double rate_hz) {
  if (!(rate_hz > 0) || !std::isfinite(rate_hz))
    throw std::invalid_argument("sample rate must be positive, got " + formatNumber(rate_hz, "%g") + " Hz");
  if (!(cutoff_hz > 0) || !(cutoff_hz < rate_hz / 2)) {
    throw std::invalid_argument("cutoff " + formatNumber(cutoff_hz, "%g") + " Hz must be above 0 and below the " +
                                "Nyquist frequency " + formatNumber(rate_hz / 2, "%g") + " Hz (sampled at " +
                                formatNumber(rate_hz, "%g") + " Hz)");
  }
}

// Direct form II transposed, starting from state z (size max(na, nb) - 1).
Eigen::VectorXd runFilter(const FilterCoefficients& c, const Eigen::VectorXd& x, Eigen::VectorXd z) {
  const Eigen::Index n = c.a.size() - 1;
  Eigen::VectorXd y(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double yi = c.b[0] * x[i] + (n > 0 ? z[0] : 0.0);
    for (Eigen::Index k = 0; k < n; ++k) {
      z[k] = c.b[k + 1] * x[i] - c.a[k + 1] * yi + (k + 1 < n ? z[k + 1] : 0.0);
    }
    y[i] = yi;
  }
  return y;
}

// One second-order section in direct form II transposed; z holds its two state values.
double stepSection(const Biquad& q, double x, double* z) {
  const double y = q.b0 * x + z[0];
  z[0] = q.b1 * x - q.a1 * y + z[1];
  z[1] = q.b2 * x - q.a2 * y;
  return y;
}

// State of a unit-DC-gain section after a long constant input of 1.
std::array<double, 2> sectionSteadyState(const Biquad& q) {
  const double z1 = q.b2 - q.a2;
  return {q.b1 - q.a1 + z1, z1};
}

// The cascade over x, every section's state started at its steady state for the value x0.
Eigen::VectorXd runSections(const std::vector<Biquad>& sections, const Eigen::VectorXd& x, double x0) {
  std::vector<std::array<double, 2>> z;
  for (const Biquad& q : sections) {
    const auto ss = sectionSteadyState(q);
    z.push_back({ss[0] * x0, ss[1] * x0});
  }
  Eigen::VectorXd y(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    double v = x[i];
    for (std::size_t k = 0; k < sections.size(); ++k) v = stepSection(sections[k], v, z[k].data());
    y[i] = v;
  }
  return y;
}

}  // namespace

std::vector<Biquad> butterworthSections(int order, double cutoff_hz, double rate_hz) {
  if (order < 1 || order > 8)
    throw std::invalid_argument("Butterworth order must be 1..8, got " + std::to_string(order));
  checkCutoff(cutoff_hz, rate_hz);
  const double warped = std::tan(kPi * cutoff_hz / rate_hz);
  std::vector<Biquad> out;
  // Conjugate pole pairs of the analog prototype, each mapped by the bilinear transform to a
  // section with a double zero at z = -1, scaled to unit gain at DC.
  for (int k = 0; k < order / 2; ++k) {
    const double angle = kPi / 2 + kPi * (2 * k + 1) / (2.0 * order);
    const std::complex<double> s = warped * std::polar(1.0, angle);
    const std::complex<double> p = (1.0 + s) / (1.0 - s);
    Biquad q;
    q.a1 = -2.0 * p.real();
    q.a2 = std::norm(p);
    const double g = (1.0 + q.a1 + q.a2) / 4.0;
    q.b0 = g, q.b1 = 2.0 * g, q.b2 = g;
    out.push_back(q);
  }
  if (order % 2) {  // the real pole s = -warped: a first-order section
    const double p = (1.0 - warped) / (1.0 + warped);
    Biquad q;
    q.a1 = -p;
    q.b0 = q.b1 = (1.0 - p) / 2.0;
    out.push_back(q);
  }
  return out;
}

FilterCoefficients butterworthLowpass(int order, double cutoff_hz, double rate_hz) {
  if (order < 1 || order > 8)
    throw std::invalid_argument("Butterworth order must be 1..8, got " + std::to_string(order));
  checkCutoff(cutoff_hz, rate_hz);
  // Bilinear transform s = (z - 1) / (z + 1) with the pre-warped cutoff.
  const double warped = std::tan(kPi * cutoff_hz / rate_hz);
  std::vector<std::complex<double>> a{1.0};  // polynomial in z^-1
  for (int k = 0; k < order; ++k) {
    const double angle = kPi / 2 + kPi * (2 * k + 1) / (2.0 * order);
    const std::complex<double> s = warped * std::polar(1.0, angle);
    const std::complex<double> pole = (1.0 + s) / (1.0 - s);
    a.push_back(0.0);
    for (std::size_t i = a.size() - 1; i > 0; --i) a[i] -= pole * a[i - 1];
  }
  FilterCoefficients c;
  c.a.resize(order + 1);
  c.b.resize(order + 1);
  double binomial = 1;
  for (int i = 0; i <= order; ++i) {
    c.a[i] = a[i].real();
    c.b[i] = binomial;
    binomial = binomial * (order - i) / (i + 1);
  }
  c.b *= c.a.sum() / c.b.sum();  // unit DC gain
  return c;
}

Eigen::VectorXd lfilter(const FilterCoefficients& c, const Eigen::VectorXd& x) {
  return runFilter(c, x, Eigen::VectorXd::Zero(c.a.size() - 1));
}

ZeroLagLowpass::ZeroLagLowpass(int order, double cutoff_hz, double rate_hz, bool correct) {
  if (order < 2 || order > 16 || order % 2)
    throw std::invalid_argument("zero-lag filter order must be even, 2..16, got " + std::to_string(order));
  checkCutoff(cutoff_hz, rate_hz);
  const int n = order / 2;
  double design_hz = cutoff_hz;
  if (correct) {
    const double C = std::pow(std::sqrt(2.0) - 1.0, 1.0 / (2.0 * n));
    design_hz = std::atan(std::tan(kPi * cutoff_hz / rate_hz) / C) * rate_hz / kPi;
  }
  sections_ = butterworthSections(n, design_hz, rate_hz);
  // Reflect about one cutoff period (the filter's memory), at least 3 state lengths.
  pad_ = std::max(3 * (n + 1), static_cast<int>(std::ceil(rate_hz / cutoff_hz)));
}

Eigen::VectorXd ZeroLagLowpass::filtfilt(const Eigen::VectorXd& x) const {
  const Eigen::Index n = x.size(), p = pad_;
  if (n <= p)
    throw std::invalid_argument("filtfilt: " + std::to_string(n) + " samples, need more than " + std::to_string(p));
  Eigen::VectorXd ext(n + 2 * p);
  for (Eigen::Index i = 0; i < p; ++i) {
    ext[i] = 2 * x[0] - x[p - i];
    ext[n + p + i] = 2 * x[n - 1] - x[n - 2 - i];
  }
  ext.segment(p, n) = x;
  Eigen::VectorXd y = runSections(sections_, ext, ext[0]).reverse();
  y = runSections(sections_, y, y[0]).reverse();
  return y.segment(p, n);
}

int ZeroLagLowpass::filterRuns(Eigen::Ref<Eigen::VectorXd> x) const {
  int skipped = 0;
  Eigen::Index i = 0;
  while (i < x.size()) {
    if (!std::isfinite(x[i])) {
      ++i;
      continue;
    }
    Eigen::Index end = i;
    while (end < x.size() && std::isfinite(x[end])) ++end;
    if (end - i > pad_)
      x.segment(i, end - i) = filtfilt(x.segment(i, end - i));
    else
      ++skipped;
    i = end;
  }
  return skipped;
}

double uniformRate(const Eigen::VectorXd& times, const std::string& what) {
  const Eigen::Index n = times.size();
  if (n < 2) throw std::invalid_argument(what + ": fewer than two samples, no sample rate");
  const double step = (times[n - 1] - times[0]) / static_cast<double>(n - 1);
  // Time columns are often rounded (to 1 ms in subject02_running_grf.mot): accept deviations
  // from the uniform grid of half a millisecond, or 1 % of a step.
  const double tolerance = std::max(0.01 * step, 5.01e-4);
  for (Eigen::Index i = 1; i < n; ++i) {
    const double deviation = times[i] - (times[0] + static_cast<double>(i) * step);
    if (!(step > 0) || !(times[i] > times[i - 1]) || std::abs(deviation) > tolerance) {
      throw std::invalid_argument(what + ": samples are not uniformly spaced (t = " + formatNumber(times[i], "%g") +
                                  " s at sample " + std::to_string(i) + ", mean step " + formatNumber(step, "%g") +
                                  " s)");
    }
  }
  return 1.0 / step;
}

void filterMarkers(io::MarkerTable& markers, int order, double cutoff_hz, Warnings* warnings) {
  if (cutoff_hz <= 0 || markers.numFrames() == 0) return;
  const double rate = markers.rate > 0 ? markers.rate : uniformRate(markers.times, "markers");
  const ZeroLagLowpass filter(order, cutoff_hz, rate);
  const int F = markers.numFrames();
  for (int m = 0; m < markers.numMarkers(); ++m) {
    int skipped = 0;
    for (int k = 0; k < 3; ++k) {
      Eigen::VectorXd x(F);
      for (int f = 0; f < F; ++f) x[f] = markers.frames[f](k, m);
      skipped = std::max(skipped, filter.filterRuns(x));
      for (int f = 0; f < F; ++f) markers.frames[f](k, m) = x[f];
    }
    if (skipped && warnings) {
      warnings->push_back("marker " + markers.names[m] + ": " + std::to_string(skipped) + " run(s) of at most " +
                          std::to_string(filter.padLength()) +
                          " frames between gaps left unfiltered (too short for a " + formatNumber(cutoff_hz, "%g") +
                          " Hz filter)");
    }
  }
}

namespace {

int filterRows(const ZeroLagLowpass& filter, Eigen::Matrix3Xd& m) {
  int skipped = 0;
  for (int k = 0; k < 3; ++k) {
    Eigen::VectorXd x = m.row(k).transpose();
    skipped = std::max(skipped, filter.filterRuns(x));
    m.row(k) = x.transpose();
  }
  return skipped;
}

}  // namespace

void filterGroundReactions(io::GroundReactions& loads, int order, double cutoff_hz,
                           const std::vector<std::vector<bool>>& loaded, Warnings* warnings) {
  if (cutoff_hz <= 0 || loads.numSamples() == 0) return;
  const ZeroLagLowpass filter(order, cutoff_hz, uniformRate(loads.times, "ground reactions"));
  for (std::size_t i = 0; i < loads.forces.size(); ++i) {
    io::AppliedForce& load = loads.forces[i];
    int skipped = filterRows(filter, load.force) + filterRows(filter, load.torque);
    Eigen::Matrix3Xd cop = load.point;
    if (!loaded.empty()) {
      for (int s = 0; s < loads.numSamples(); ++s)
        if (!loaded[i][s]) cop.col(s).setConstant(std::nan(""));
    }
    const int skippedCop = filterRows(filter, cop);
    for (int s = 0; s < loads.numSamples(); ++s)
      if (loaded.empty() || loaded[i][s]) load.point.col(s) = cop.col(s);
    if ((skipped || skippedCop) && warnings) {
      warnings->push_back("load " + load.name + " (" + load.body + "): " + std::to_string(skipped + skippedCop) +
                          " run(s) of at most " + std::to_string(filter.padLength()) +
                          " samples left unfiltered (gaps or short contacts)");
    }
  }
}

}  // namespace rea::prep
