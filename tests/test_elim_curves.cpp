// The tracked curves of paper Eq. 3: the basis integrals Phi1, Phi2 are the integrals of phi
// (quadrature and central differences), fitCurves reproduces a signal of the basis span and
// approximates a smooth periodic one within its Fourier tail, and TrackedCurves::evaluate is
// the basis combined with the coefficients and integration constants.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <stdexcept>

#include "rea/elim/curves.hpp"
#include "rea/elim/initial_motion.hpp"

namespace {

namespace R = rea::elim;
using Basis = Eigen::VectorXd;
constexpr int kTerms = R::curveTerms(R::kPaperHarmonics);

constexpr double kPi = 3.14159265358979323846;

struct BasisAt {
  Basis phi, Phi1, Phi2;
};

/// 1/(2 + cos θ) + 0.3 sin θ, θ = 2π t / period: smooth and periodic, with every harmonic
/// (the k-th of amplitude (2/√3) (2 − √3)^k).
Eigen::MatrixXd gaitLikeSignal(const Eigen::VectorXd& times, double period) {
  Eigen::MatrixXd values(times.size(), 1);
  for (Eigen::Index f = 0; f < times.size(); ++f) {
    const double th = 2.0 * kPi * times[f] / period;
    values(f, 0) = 1.0 / (2.0 + std::cos(th)) + 0.3 * std::sin(th);
  }
  return values;
}

BasisAt basisAt(double t, double omega, int harmonics = R::kPaperHarmonics) {
  const int terms = R::curveTerms(harmonics);
  BasisAt b{Basis(terms), Basis(terms), Basis(terms)};
  R::curveBasis(t, omega, harmonics, b.phi.data(), b.Phi1.data(), b.Phi2.data());
  return b;
}

/// Composite Simpson's rule of basis component `which` (0 phi, 1 Phi1) over [0, t], all terms.
Basis simpson(double t, double omega, int harmonics, int which, int intervals) {
  const double h = t / intervals;
  Basis sum = Basis::Zero(R::curveTerms(harmonics));
  for (int i = 0; i <= intervals; ++i) {
    const BasisAt b = basisAt(i * h, omega, harmonics);
    const double w = (i == 0 || i == intervals) ? 1.0 : (i % 2 ? 4.0 : 2.0);
    sum += w * (which == 0 ? b.phi : b.Phi1);
  }
  return sum * (h / 3.0);
}

// Phi1 = ∫₀ᵗ phi and Phi2 = ∫₀ᵗ Phi1, term by term, against Simpson's rule with 20000 intervals
// (its error, h⁴ t max|f''''| / 180, is below 1e-14 even for cos 8ωt at T = 0.3 s), for the
// paper's 8 harmonics and for 24 over a window three times as long (the same highest frequency).
TEST(ReaCurves, BasisIntegralsMatchQuadrature) {
  for (int H : {R::kPaperHarmonics, 24}) {
    SCOPED_TRACE("harmonics " + std::to_string(H));
    const double T = 0.3 * H / R::kPaperHarmonics, omega = 2.0 * kPi / T;
    double worst = 0.0;
    for (double t : {0.0, 0.0371, 0.137, 0.25, 0.3, 0.47}) {
      const BasisAt b = basisAt(t * T / 0.3, omega, H);
      if (t == 0.0) {
        EXPECT_EQ(b.Phi1.cwiseAbs().maxCoeff(), 0.0);
        EXPECT_EQ(b.Phi2.cwiseAbs().maxCoeff(), 0.0);
        continue;
      }
      const double tt = t * T / 0.3;
      const int intervals = 20000 * H / R::kPaperHarmonics;  // the same steps per wavelength
      const Basis q1 = simpson(tt, omega, H, 0, intervals), q2 = simpson(tt, omega, H, 1, intervals);
      for (int k = 0; k < R::curveTerms(H); ++k) {
        SCOPED_TRACE("t " + std::to_string(tt) + " term " + std::to_string(k));
        EXPECT_NEAR(b.Phi1[k], q1[k], 1e-12);
        EXPECT_NEAR(b.Phi2[k], q2[k], 1e-12);
        worst = std::max({worst, std::abs(b.Phi1[k] - q1[k]), std::abs(b.Phi2[k] - q2[k])});
      }
      // The paper's order: 1, t, t², t³, then cos kωt, sin kωt.
      EXPECT_DOUBLE_EQ(b.phi[0], 1.0);
      EXPECT_DOUBLE_EQ(b.phi[3], tt * tt * tt);
      EXPECT_DOUBLE_EQ(b.phi[4], std::cos(omega * tt));
      EXPECT_DOUBLE_EQ(b.phi[5], std::sin(omega * tt));
      EXPECT_DOUBLE_EQ(b.phi[2 * H + 2], std::cos(H * omega * tt));
      EXPECT_DOUBLE_EQ(b.phi[2 * H + 3], std::sin(H * omega * tt));
    }
    std::cout << H << " harmonics: basis integrals vs Simpson: max |difference| " << worst << "\n";
  }
}

// d/dt Phi1 = phi and d/dt Phi2 = Phi1 by central differences, h = 1e-6 (truncation
// h² (8ω)³ / 6 ≈ 2e-8 for the highest harmonic at T = 1 s, rounding ≈ 1e-10).
TEST(ReaCurves, BasisDerivativesMatchCentralDifferences) {
  for (int H : {R::kPaperHarmonics, 24}) {
    SCOPED_TRACE("harmonics " + std::to_string(H));
    const double T = 1.0 * H / R::kPaperHarmonics, omega = 2.0 * kPi / T, h = 1e-6;
    double worst = 0.0;
    for (double t : {0.013, 0.2, 0.5, 0.77, 1.0}) {
      t *= T;
      const BasisAt b = basisAt(t, omega, H), p = basisAt(t + h, omega, H), m = basisAt(t - h, omega, H);
      const Basis d1 = (p.Phi1 - m.Phi1) / (2 * h), d2 = (p.Phi2 - m.Phi2) / (2 * h);
      for (int k = 0; k < R::curveTerms(H); ++k) {
        SCOPED_TRACE("t " + std::to_string(t) + " term " + std::to_string(k));
        EXPECT_NEAR(d1[k], b.phi[k], 1e-7);
        EXPECT_NEAR(d2[k], b.Phi1[k], 1e-7);
        worst = std::max({worst, std::abs(d1[k] - b.phi[k]), std::abs(d2[k] - b.Phi1[k])});
      }
    }
    std::cout << H << " harmonics: basis derivatives vs central differences: max |difference| " << worst << "\n";
  }
}

/// A TrackedCurves of n coordinates with random constants and coefficients `terms` (others 0).
R::TrackedCurves randomCurves(int n, double period, const std::vector<int>& terms, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  R::TrackedCurves c;
  c.omega = 2.0 * kPi / period;
  c.q0 = Eigen::VectorXd::NullaryExpr(n, [&] { return u(rng); });
  c.v0 = Eigen::VectorXd::NullaryExpr(n, [&] { return 2.0 * u(rng); });
  c.a = Eigen::MatrixXd::Zero(n, kTerms);
  for (int j = 0; j < n; ++j)
    for (int k : terms) c.a(j, k) = 20.0 * u(rng);
  return c;
}

TEST(ReaCurves, EvaluateIsTheBasisWithConstants) {
  std::mt19937 rng(7);
  std::vector<int> all;
  for (int k = 0; k < kTerms; ++k) all.push_back(k);
  const R::TrackedCurves c = randomCurves(4, 0.3, all, rng);
  R::CurvePoint pt, pp, pm;
  for (R::CurvePoint* x : {&pt, &pp, &pm}) {
    x->q.resize(4);
    x->v.resize(4);
    x->a.resize(4);
  }
  const double h = 1e-6;
  for (double t : {0.0, 0.05, 0.1234, 0.3}) {
    SCOPED_TRACE("t " + std::to_string(t));
    c.evaluate(t, pt);
    const BasisAt b = basisAt(t, c.omega);
    EXPECT_EQ(pt.phi, b.phi);
    EXPECT_EQ(pt.Phi1, b.Phi1);
    EXPECT_EQ(pt.Phi2, b.Phi2);
    for (int j = 0; j < 4; ++j) {
      double a = 0, v = c.v0[j], q = c.q0[j] + c.v0[j] * t;
      for (int k = 0; k < kTerms; ++k) {
        a += c.a(j, k) * b.phi[k];
        v += c.a(j, k) * b.Phi1[k];
        q += c.a(j, k) * b.Phi2[k];
      }
      EXPECT_NEAR(pt.a[j], a, 1e-12 * (1 + std::abs(a)));
      EXPECT_NEAR(pt.v[j], v, 1e-12 * (1 + std::abs(v)));
      EXPECT_NEAR(pt.q[j], q, 1e-12 * (1 + std::abs(q)));
    }
    if (t == 0.0) {
      EXPECT_EQ(pt.q, c.q0);  // the integration constants are the values at the window start
      EXPECT_EQ(pt.v, c.v0);
      continue;
    }
    // q̇' and q̈' are the time derivatives of q' and q̇'.
    c.evaluate(t + h, pp);
    c.evaluate(t - h, pm);
    const Eigen::VectorXd dq = (pp.q - pm.q) / (2 * h), dv = (pp.v - pm.v) / (2 * h);
    EXPECT_LT((dq - pt.v).cwiseAbs().maxCoeff(), 1e-6 * (1 + pt.v.cwiseAbs().maxCoeff()));
    EXPECT_LT((dv - pt.a).cwiseAbs().maxCoeff(), 1e-6 * (1 + pt.a.cwiseAbs().maxCoeff()));
  }
}

// A signal in the span (cubic acceleration, the first two harmonics, integration constants)
// sampled at 100 Hz over a 0.3 s window is reproduced to 1e-9 by the fit, at the frames and
// between them, in position, velocity and acceleration.
TEST(ReaCurves, FitReproducesASignalInTheSpan) {
  std::mt19937 rng(11);
  const double T = 0.3;
  const int n = 3, frames = 31;
  const R::TrackedCurves truth = randomCurves(n, T, {0, 1, 2, 3, 4, 5, 6, 7}, rng);
  const Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(frames, 0.0, T);
  Eigen::MatrixXd values(frames, n);
  R::CurvePoint x, y;
  for (R::CurvePoint* p : {&x, &y}) {
    p->q.resize(n);
    p->v.resize(n);
    p->a.resize(n);
  }
  for (int f = 0; f < frames; ++f) {
    truth.evaluate(times[f], x);
    values.row(f) = x.q.transpose();
  }
  const R::TrackedCurves fit = R::fitCurves(times, values, T);
  ASSERT_EQ(fit.size(), n);
  EXPECT_DOUBLE_EQ(fit.omega, 2.0 * kPi / T);
  const double qscale = values.cwiseAbs().maxCoeff();
  double eq = 0, ev = 0, ea = 0, vscale = 0, ascale = 0;
  for (int i = 0; i <= 2 * (frames - 1); ++i) {  // frames and midpoints
    const double t = 0.5 * i * (T / (frames - 1));
    truth.evaluate(t, x);
    fit.evaluate(t, y);
    eq = std::max(eq, (x.q - y.q).cwiseAbs().maxCoeff());
    ev = std::max(ev, (x.v - y.v).cwiseAbs().maxCoeff());
    ea = std::max(ea, (x.a - y.a).cwiseAbs().maxCoeff());
    vscale = std::max(vscale, x.v.cwiseAbs().maxCoeff());
    ascale = std::max(ascale, x.a.cwiseAbs().maxCoeff());
  }
  std::cout << "fit of an in-span signal: max |q error| " << eq << " (|q| " << qscale << "), |v error| " << ev
            << " (|v| " << vscale << "), |a error| " << ea << " (|a| " << ascale << ")\n";
  EXPECT_LT(eq, 1e-9 * qscale);
  EXPECT_LT(ev, 1e-9 * vscale);
  EXPECT_LT(ea, 1e-9 * ascale);
  EXPECT_LT((fit.q0 - truth.q0).cwiseAbs().maxCoeff(), 1e-9 * qscale);
  EXPECT_LT((fit.v0 - truth.v0).cwiseAbs().maxCoeff(), 1e-9 * vscale);
}

// f(θ) = 1 / (2 + cos θ) + 0.3 sin θ over one period: its Fourier coefficients beyond the
// first are c_k = (2/√3) (−r)^k, r = 2 − √3, so the truncation after harmonic 8 (which the
// span holds) is off by at most Σ_{k≥9} |c_k| ≈ 1.1e-5 anywhere: the least-squares fit's RMS
// residual over the frames cannot be larger.
TEST(ReaCurves, FitOfAPeriodicSignalLeavesOnlyTheFourierTail) {
  const double T = 1.1;
  const int frames = 111;
  const double r = 2.0 - std::sqrt(3.0);
  const double tail = (2.0 / std::sqrt(3.0)) * std::pow(r, 9) / (1.0 - r);
  const Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(frames, 0.0, T);
  const Eigen::MatrixXd values = gaitLikeSignal(times, T);
  const R::TrackedCurves fit = R::fitCurves(times, values, T);
  R::CurvePoint y;
  y.q.resize(1);
  y.v.resize(1);
  y.a.resize(1);
  double sum = 0, worst = 0;
  for (int f = 0; f < frames; ++f) {
    fit.evaluate(times[f], y);
    const double e = y.q[0] - values(f, 0);
    sum += e * e;
    worst = std::max(worst, std::abs(e));
  }
  const double rms = std::sqrt(sum / frames);
  std::cout << "periodic fit: RMS residual " << rms << ", max " << worst << ", Fourier tail bound " << tail << "\n";
  EXPECT_LT(rms, tail);
  EXPECT_GT(rms, 0.0);  // the signal is not in the span: something is left
}

/// RMS of the fit of `harmonics` harmonics to the gait-like signal over `cycles` of its period,
/// checked against the residual evaluated frame by frame.
double fitRmsOverCycles(int cycles, int harmonics) {
  const double cycle = 1.1, T = cycles * cycle;
  const int frames = 100 * cycles + 1;
  const Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(frames, 0.0, T);
  const Eigen::MatrixXd values = gaitLikeSignal(times, cycle);
  const R::TrackedCurves fit = R::fitCurves(times, values, T, harmonics);
  EXPECT_EQ(fit.terms(), 4 + 2 * harmonics);
  EXPECT_EQ(fit.a.cols(), fit.terms());
  R::CurvePoint y(1, fit.terms());
  double sum = 0;
  for (int f = 0; f < frames; ++f) {
    fit.evaluate(times[f], y);
    sum += std::pow(y.q[0] - values(f, 0), 2);
  }
  const double rms = R::curveFitRms(fit, times, values)[0];
  EXPECT_NEAR(rms, std::sqrt(sum / frames), 1e-12);
  return rms;
}

// Eq. 3 has 8 harmonics of its window: over one period of a gait-like signal it holds the
// signal's first 8 harmonics, over three periods only the first 2 (the window's 3rd and 6th).
// 24 harmonics of the three-period window hold the signal's first 8 again.
// curveFitRms reports what is left, and agrees with the residual evaluated frame by frame.
TEST(ReaCurves, FitRmsGrowsWhenTheWindowHoldsSeveralCycles) {
  const double one = fitRmsOverCycles(1, 8), three = fitRmsOverCycles(3, 8), three24 = fitRmsOverCycles(3, 24);
  std::cout << "Eq. 3 fit RMS over one cycle " << one << ", over three " << three << ", over three with 24 harmonics "
            << three24 << "\n";
  EXPECT_GT(three, 100.0 * one);
  EXPECT_LT(three24, 2.0 * one);
}

// harmonicsToFollow: the paper's 8 where they suffice (one cycle), else the fewest that follow
// the signal within the tolerance: the one chosen does, the one before it does not.
TEST(ReaCurves, HarmonicsToFollowTakesTheFewestThatFollow) {
  const double cycle = 1.1, tol = 1e-4;
  for (int cycles : {1, 3}) {
    SCOPED_TRACE(std::to_string(cycles) + " cycles");
    const Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(100 * cycles + 1, 0.0, cycles * cycle);
    const Eigen::MatrixXd values = gaitLikeSignal(times, cycle);
    const int h = R::harmonicsToFollow(times, values, cycles * cycle, Eigen::VectorXd::Constant(1, tol));
    std::cout << cycles << " cycle(s): " << h << " harmonics\n";
    if (cycles == 1) {
      EXPECT_EQ(h, R::kPaperHarmonics);
    } else {
      EXPECT_GT(h, R::kPaperHarmonics);
      EXPECT_GT(fitRmsOverCycles(3, h - 1), tol);
    }
    EXPECT_LE(fitRmsOverCycles(cycles, h), tol);
  }
  // A window too short for more keeps what it can hold: 30 frames, (30 - 6) / 2 = 12 at most.
  const Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(30, 0.0, 3.3);
  EXPECT_EQ(R::maxHarmonicsFor(30), 12);
  EXPECT_EQ(R::harmonicsToFollow(times, gaitLikeSignal(times, 0.2), 3.3, Eigen::VectorXd::Constant(1, 1e-9)), 12);
}

// comDriftBeyondInitialState: a constant force F on mass m over T leaves x = F t² / 2m, whose
// least-squares line over [0, T] misses it by at most F T² / 12m (at the ends); a kick in the
// first frames only changes the velocity, which the line absorbs; no force, no drift.
TEST(ReaCurves, ComDriftBeyondTheInitialState) {
  const int frames = 2001;
  const double T = 2.0, m = 60.0;
  const Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(frames, 0.0, T).array() + 11.0;
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(frames, 3);
  EXPECT_EQ(R::comDriftBeyondInitialState(times, F, m), 0.0);
  F.col(0).setConstant(6.0);
  const double expected = 6.0 * T * T / (12.0 * m);  // the continuous fit; 2001 frames are within 0.1 %
  EXPECT_NEAR(R::comDriftBeyondInitialState(times, F, m), expected, 1e-3 * expected);
  F.setZero();
  F.block(0, 1, 3, 1).setConstant(600.0);  // 1.2 N s in the first 2 ms: 20 mm/s, 40 mm over T
  const double kick = R::comDriftBeyondInitialState(times, F, m);
  std::cout << "drift after a kick at the start: " << kick << " m\n";
  EXPECT_LT(kick, 1e-4);
}

TEST(ReaCurves, FitRejectsBadInput) {
  const Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(5, 0.0, 0.04);
  EXPECT_THROW(R::fitCurves(times, Eigen::MatrixXd::Zero(5, 2), 0.0), std::invalid_argument);
  EXPECT_THROW(R::fitCurves(times, Eigen::MatrixXd::Zero(4, 2), 0.04), std::invalid_argument);
  EXPECT_THROW(R::fitCurves(times, Eigen::MatrixXd::Zero(5, 2), 0.04, 0), std::invalid_argument);
  EXPECT_THROW(R::fitCurves(times, Eigen::MatrixXd::Zero(5, 2), 0.04, R::kMaxHarmonics + 1), std::invalid_argument);
  EXPECT_THROW(R::harmonicsToFollow(times, Eigen::MatrixXd::Zero(5, 2), 0.04, Eigen::VectorXd::Zero(1)),
               std::invalid_argument);
}

}  // namespace
