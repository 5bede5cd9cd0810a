// Zero-lag Butterworth: coefficients, frequency response, phase, DC gain, gaps.
#include "rea/trial/filter.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace rea::prep;

namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::VectorXd sine(double hz, double rate, int n, double phase = 0) {
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x[i] = std::sin(2 * kPi * hz * i / rate + phase);
  return x;
}

// Amplitude and phase of the `hz` component of y over [from, to), by least squares.
std::pair<double, double> component(const Eigen::VectorXd& y, double hz, double rate, int from, int to) {
  double s = 0, c = 0;
  for (int i = from; i < to; ++i) {
    s += y[i] * std::sin(2 * kPi * hz * i / rate);
    c += y[i] * std::cos(2 * kPi * hz * i / rate);
  }
  const double n = (to - from) / 2.0;
  return {std::hypot(s, c) / n, std::atan2(c, s)};
}

}  // namespace

TEST(Butterworth, MatchesPublishedCoefficients) {
  // scipy.signal.butter(2, 0.2): cutoff 0.1 x the sample rate.
  const FilterCoefficients c = butterworthLowpass(2, 10, 100);
  EXPECT_NEAR(c.b[0], 0.0674552739, 1e-9);
  EXPECT_NEAR(c.b[1], 0.1349105478, 1e-9);
  EXPECT_NEAR(c.b[2], 0.0674552739, 1e-9);
  EXPECT_NEAR(c.a[1], -1.1429805025, 1e-9);
  EXPECT_NEAR(c.a[2], 0.4128015981, 1e-9);
}

TEST(Butterworth, SinglePassIsMinus3dBAtCutoff) {
  for (int order : {1, 2, 3, 4, 6}) {
    const FilterCoefficients c = butterworthLowpass(order, 6, 600);
    const Eigen::VectorXd y = lfilter(c, sine(6, 600, 12000));
    EXPECT_NEAR(component(y, 6, 600, 6000, 12000).first, std::sqrt(0.5), 2e-3) << order;
  }
}

TEST(Butterworth, RejectsCutoffAtOrAboveNyquist) {
  EXPECT_THROW(butterworthLowpass(2, 30, 60), std::invalid_argument);
  EXPECT_THROW(butterworthLowpass(2, 0, 60), std::invalid_argument);
  EXPECT_THROW(ZeroLagLowpass(4, 31, 60), std::invalid_argument);
  EXPECT_THROW(ZeroLagLowpass(3, 6, 60), std::invalid_argument);  // odd zero-lag order
}

TEST(ZeroLag, CorrectedCutoffIsMinus3dBAndUncorrectedMinus6dB) {
  for (double rate : {60.0, 600.0}) {
    for (int order : {2, 4, 8}) {
      const int n = static_cast<int>(20 * rate);
      const Eigen::VectorXd x = sine(6, rate, n);
      const Eigen::VectorXd y = ZeroLagLowpass(order, 6, rate).filtfilt(x);
      EXPECT_NEAR(component(y, 6, rate, n / 4, 3 * n / 4).first, std::sqrt(0.5), 3e-3)
          << rate << " Hz, order " << order;
      const Eigen::VectorXd u = ZeroLagLowpass(order, 6, rate, false).filtfilt(x);
      EXPECT_NEAR(component(u, 6, rate, n / 4, 3 * n / 4).first, 0.5, 3e-3);
    }
  }
}

TEST(ZeroLag, NoPhaseLag) {
  const double rate = 100;
  const int n = 4000;
  const ZeroLagLowpass f(4, 6, rate);
  for (double hz : {1.0, 3.0, 6.0, 9.0}) {
    const auto [amp, phase] = component(f.filtfilt(sine(hz, rate, n)), hz, rate, 1000, 3000);
    EXPECT_GT(amp, 0.05);
    EXPECT_NEAR(phase, 0.0, 1e-6) << hz << " Hz";
  }
  // Cross-correlation of a broadband signal with its filtered copy peaks at lag 0.
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  for (int k = 1; k <= 20; ++k) x += sine(0.45 * k, rate, n, 0.7 * k) / k;
  const Eigen::VectorXd y = f.filtfilt(x);
  int best = 99;
  double bestValue = -1e300;
  for (int lag = -20; lag <= 20; ++lag) {
    double s = 0;
    for (int i = 500; i < n - 500; ++i) s += x[i] * y[i + lag];
    if (s > bestValue) bestValue = s, best = lag;
  }
  EXPECT_EQ(best, 0);
}

TEST(ZeroLag, UnitDcGainAndLinearTrendsPreserved) {
  const ZeroLagLowpass f(4, 6, 60);
  const Eigen::VectorXd c = Eigen::VectorXd::Constant(100, 3.25);
  EXPECT_LT((f.filtfilt(c) - c).cwiseAbs().maxCoeff(), 1e-9);
  // Odd reflection keeps a ramp nearly a ramp even at the ends (small start-up transient).
  const Eigen::VectorXd ramp = Eigen::VectorXd::LinSpaced(100, -1, 2);
  EXPECT_LT((f.filtfilt(ramp) - ramp).cwiseAbs().maxCoeff(), 1e-3);
}

TEST(ZeroLag, GapsStayNaNAndRunsAreFilteredSeparately) {
  const ZeroLagLowpass f(4, 6, 60);
  Eigen::VectorXd x = sine(2, 60, 200) + sine(25, 60, 200) * 0.3;
  const Eigen::VectorXd original = x;
  for (int i = 80; i < 90; ++i) x[i] = std::nan("");
  for (int i = 150; i < 155; ++i) x[i] = std::nan("");  // leaves a run 155..199 and 90..149
  x[195] = std::nan("");                                // short run 196..199 stays raw
  Eigen::VectorXd y = x;
  EXPECT_EQ(f.filterRuns(y), 1);
  for (int i = 0; i < 200; ++i) {
    EXPECT_EQ(std::isnan(y[i]), std::isnan(x[i])) << i;
  }
  for (int i = 196; i < 200; ++i) EXPECT_EQ(y[i], x[i]);
  EXPECT_EQ(y.segment(0, 80), f.filtfilt(x.segment(0, 80)));
  // The 25 Hz component is removed in the middle of a run.
  EXPECT_NEAR(y[40], std::sin(2 * kPi * 2 * 40 / 60.0), 0.06);
}

TEST(ZeroLag, MarkerTableFilteringWarnsAboutShortRuns) {
  rea::io::MarkerTable t;
  t.rate = 60;
  t.names = {"A"};
  for (int f = 0; f < 100; ++f) {
    t.times.conservativeResize(f + 1);
    t.times[f] = f / 60.0;
    t.frames.push_back(Eigen::Vector3d(f / 60.0, 1, 2));
  }
  t.frames[50].setConstant(std::nan(""));
  t.frames[55].setConstant(std::nan(""));
  Warnings w;
  filterMarkers(t, 4, 6, &w);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("marker A: 1 run(s)"), std::string::npos) << w[0];
  EXPECT_TRUE(t.frames[50].hasNaN());
  EXPECT_NEAR(t.frames[20](0), 20 / 60.0, 1e-6);
  EXPECT_THROW(filterMarkers(t, 4, 30, &w), std::invalid_argument);
}

TEST(ZeroLag, UniformRate) {
  EXPECT_NEAR(uniformRate(Eigen::VectorXd::LinSpaced(601, 0, 1), "x"), 600, 1e-9);
  Eigen::VectorXd t(4);
  t << 0, 0.1, 0.3, 0.4;
  EXPECT_THROW(uniformRate(t, "x"), std::invalid_argument);
}

// Every zero-lag order the config accepts, at the rates labs record markers and plates with,
// at a gait cutoff: -3 dB at the cutoff, a step settles at its final value, DC passes exactly.
// (The single transfer-function form gave 0.877 at the cutoff and a step settling at 0.87 for
// order 8 at 6 Hz / 2000 Hz.)
TEST(ZeroLag, EveryAcceptedOrderIsAccurateAtLabRates) {
  for (double rate : {100.0, 200.0, 500.0, 1000.0, 2000.0}) {
    for (int order = 2; order <= 16; order += 2) {
      const double fc = 6.0;
      const ZeroLagLowpass f(order, fc, rate);
      const int n = int(40 * rate / fc);  // 40 periods of the cutoff
      const Eigen::VectorXd y = f.filtfilt(sine(fc, rate, n));
      EXPECT_NEAR(component(y, fc, rate, n / 4, 3 * n / 4).first, std::sqrt(0.5), 2e-3)
          << "order " << order << " at " << rate << " Hz";
      Eigen::VectorXd step = Eigen::VectorXd::Zero(n);
      step.tail(n / 2).setOnes();
      const Eigen::VectorXd s = f.filtfilt(step);
      EXPECT_NEAR(s[n - 1 - n / 8], 1.0, 1e-6) << "order " << order << " at " << rate << " Hz";
      EXPECT_NEAR(s[n / 8], 0.0, 1e-6) << "order " << order << " at " << rate << " Hz";
      const Eigen::VectorXd dc = f.filtfilt(Eigen::VectorXd::Constant(n, 3.5));
      EXPECT_LT((dc.array() - 3.5).abs().maxCoeff(), 1e-9) << "order " << order << " at " << rate;
    }
  }
}

TEST(Butterworth, SectionsEqualTheTransferFunctionWhereThatIsAccurate) {
  // Low order, moderate cutoff: both forms must give the same response to a sine.
  const FilterCoefficients c = butterworthLowpass(3, 10, 100);
  const std::vector<Biquad> sos = butterworthSections(3, 10, 100);
  ASSERT_EQ(sos.size(), 2u);
  const Eigen::VectorXd x = sine(7, 100, 400);
  Eigen::VectorXd y = x;
  for (const Biquad& q : sos) {
    double z0 = 0, z1 = 0;
    for (Eigen::Index i = 0; i < y.size(); ++i) {
      const double v = q.b0 * y[i] + z0;
      z0 = q.b1 * y[i] - q.a1 * v + z1;
      z1 = q.b2 * y[i] - q.a2 * v;
      y[i] = v;
    }
  }
  EXPECT_LT((y - lfilter(c, x)).cwiseAbs().maxCoeff(), 1e-12);
}
