// Zero-lag Butterworth low-pass filtering of gait signals with gaps.
//
// Conventions (so that a "4th-order 6 Hz filter" means what biomechanists mean, Winter 2009):
//  * `order` of a zero-lag filter is the order of the combined forward + backward response, so
//    it must be even; each pass is a Butterworth of order/2.
//  * Two passes square the magnitude response, which would put the cutoff at -6 dB. We correct
//    the design cutoff so the *combined* response is -3 dB at the requested cutoff:
//    tan(pi fc' / fs) = tan(pi fc / fs) / C with C = (2^(1/2) - 1)^(1/(2 n)), n = order/2
//    (Winter's correction, applied to the pre-warped frequency of the bilinear transform).
//  * Ends are reflect-padded (odd reflection about the end value) by `padLength` samples and
//    the filter state starts at its steady state for the first padded value, which removes
//    most start-up transients.
//  * NaN marks missing samples. Each contiguous run of finite samples is filtered on its own;
//    gaps stay NaN. A run of at most padLength samples cannot be padded and is left unfiltered
//    with a warning (it is too short for the filter to mean anything).
#pragma once

#include "rea/io/error.hpp"
#include "rea/io/external_loads.hpp"
#include "rea/io/marker_table.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace rea::prep {

using io::Warnings;

/// Transfer function b(z)/a(z), a[0] == 1, unit gain at DC.
struct FilterCoefficients {
  Eigen::VectorXd b, a;
};

/// Digital Butterworth low-pass of the given single-pass order (1..8) by the bilinear transform
/// with pre-warping; -3 dB at cutoff_hz. Throws std::invalid_argument unless
/// 0 < cutoff_hz < rate_hz / 2. The single polynomial is for inspection and low orders only:
/// at gait cutoffs and lab rates (6 Hz at 2000 Hz, order 8) its poles crowd at z = 1 and
/// rounding moves them (gain 0.877 at the cutoff); filtering uses butterworthSections.
FilterCoefficients butterworthLowpass(int order, double cutoff_hz, double rate_hz);

/// One second-order section b(z)/a(z), a0 = 1 (a first-order one has b2 = a2 = 0).
struct Biquad {
  double b0 = 0, b1 = 0, b2 = 0, a1 = 0, a2 = 0;
};

/// The same Butterworth as cascaded sections (one per conjugate pole pair, plus a first-order
/// one for odd orders), each with unit DC gain: accurate at every order 1..8 and every rate.
std::vector<Biquad> butterworthSections(int order, double cutoff_hz, double rate_hz);

/// One causal pass (direct form II transposed), state started at zero.
Eigen::VectorXd lfilter(const FilterCoefficients& c, const Eigen::VectorXd& x);

/// A zero-lag low-pass: order (even, 2..16) of the combined response and cutoff, -3 dB at the
/// cutoff after the two-pass correction above (correct = false designs each pass for -3 dB,
/// giving -6 dB combined).
class ZeroLagLowpass {
 public:
  ZeroLagLowpass(int order, double cutoff_hz, double rate_hz, bool correct = true);
  /// Samples of reflection at each end (and the shortest run that gets filtered, plus one).
  int padLength() const { return pad_; }
  /// The single-pass design, as second-order sections.
  const std::vector<Biquad>& sections() const { return sections_; }
  /// Filters one signal with no NaN (throws std::invalid_argument if shorter than pad + 1).
  Eigen::VectorXd filtfilt(const Eigen::VectorXd& x) const;
  /// Filters each finite run of x; gaps stay NaN. Returns the number of runs left unfiltered
  /// because they were too short.
  int filterRuns(Eigen::Ref<Eigen::VectorXd> x) const;

 private:
  std::vector<Biquad> sections_;
  int pad_ = 0;
};

/// Filters every marker coordinate in place (gaps stay NaN). Warns per marker with runs too
/// short to filter. cutoff_hz <= 0 does nothing. Throws std::invalid_argument for a cutoff at
/// or above the Nyquist frequency of the markers.
void filterMarkers(io::MarkerTable& markers, int order, double cutoff_hz, Warnings* warnings = nullptr);

/// Filters force and torque of every load in place, and the point (COP) only over the samples
/// where `loaded[i][k]` is true (the COP is meaningless elsewhere). Pass an empty `loaded` to
/// filter the point everywhere. The sample rate is taken from the times (they must be uniform
/// to 1 %, else std::invalid_argument).
void filterGroundReactions(io::GroundReactions& loads, int order, double cutoff_hz,
                           const std::vector<std::vector<bool>>& loaded = {}, Warnings* warnings = nullptr);

/// Mean sample rate of a uniformly sampled time vector; throws std::invalid_argument naming
/// `what` if a time is off the uniform grid by more than max(1 % of a step, 0.5 ms: rounded
/// time columns), times do not increase, or there are fewer than two samples.
double uniformRate(const Eigen::VectorXd& times, const std::string& what);

}  // namespace rea::prep
