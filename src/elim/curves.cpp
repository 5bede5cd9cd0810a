#include "rea/elim/curves.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rea::elim {

void curveBasis(double t, double omega, int harmonics, double* phi, double* Phi1, double* Phi2) {
  // Polynomial terms: t^m -> t^(m+1)/(m+1) -> t^(m+2)/((m+1)(m+2)).
  double tm = 1.0;
  for (int m = 0; m < 4; ++m) {
    phi[m] = tm;
    Phi1[m] = tm * t / (m + 1);
    Phi2[m] = tm * t * t / ((m + 1) * (m + 2));
    tm *= t;
  }
  // cos kωt -> sin(kωt)/(kω) -> (1 − cos kωt)/(kω)²;
  // sin kωt -> (1 − cos kωt)/(kω) -> t/(kω) − sin(kωt)/(kω)².
  for (int k = 1; k <= harmonics; ++k) {
    const double w = k * omega, c = std::cos(w * t), s = std::sin(w * t);
    const int ic = 2 * k + 2, is = 2 * k + 3;
    phi[ic] = c;
    Phi1[ic] = s / w;
    Phi2[ic] = (1.0 - c) / (w * w);
    phi[is] = s;
    Phi1[is] = (1.0 - c) / w;
    Phi2[is] = t / w - s / (w * w);
  }
}

void TrackedCurves::evaluate(double t, CurvePoint& out) const {
  if (out.phi.size() != terms()) out.phi.resize(terms()), out.Phi1.resize(terms()), out.Phi2.resize(terms());
  curveBasis(t, omega, harmonics, out.phi.data(), out.Phi1.data(), out.Phi2.data());
  out.a.noalias() = a * out.phi;
  out.v.noalias() = a * out.Phi1;
  out.v += v0;
  out.q.noalias() = a * out.Phi2;
  out.q += q0 + v0 * t;
}

TrackedCurves fitCurves(const Eigen::VectorXd& times, const Eigen::MatrixXd& values, double period, int harmonics) {
  if (!(period > 0.0)) throw std::invalid_argument("fitCurves: the window length must be positive");
  if (times.size() != values.rows()) throw std::invalid_argument("fitCurves: times and values differ in length");
  if (harmonics < 1 || harmonics > kMaxHarmonics)
    throw std::invalid_argument("fitCurves: harmonics must be in 1.." + std::to_string(kMaxHarmonics));
  const int frames = int(times.size()), terms = curveTerms(harmonics);
  TrackedCurves curves;
  curves.omega = 2.0 * M_PI / period;
  curves.harmonics = harmonics;
  // Columns: q'(0), q̇'(0) t, then Phi2 of each basis term.
  Eigen::MatrixXd X(frames, terms + 2);
  Eigen::VectorXd phi(terms), Phi1(terms), Phi2(terms);
  for (int f = 0; f < frames; ++f) {
    curveBasis(times[f], curves.omega, harmonics, phi.data(), Phi1.data(), Phi2.data());
    X(f, 0) = 1.0;
    X(f, 1) = times[f];
    X.row(f).tail(terms) = Phi2.transpose();
  }
  const Eigen::VectorXd scale = X.colwise().norm().transpose().cwiseMax(1e-300);
  const Eigen::MatrixXd Xs = X * scale.cwiseInverse().asDiagonal();
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(Xs);
  cod.setThreshold(1e-10);
  const Eigen::MatrixXd coef = scale.cwiseInverse().asDiagonal() * cod.solve(values);
  curves.q0 = coef.row(0).transpose();
  curves.v0 = coef.row(1).transpose();
  curves.a = coef.bottomRows(terms).transpose();
  return curves;
}

Eigen::VectorXd curveFitRms(const TrackedCurves& curves, const Eigen::VectorXd& times, const Eigen::MatrixXd& values) {
  if (times.size() != values.rows() || values.cols() != curves.size())
    throw std::invalid_argument("curveFitRms: times, values and curves differ in size");
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(curves.size());
  CurvePoint point(curves.size(), curves.terms());
  for (Eigen::Index f = 0; f < times.size(); ++f) {
    curves.evaluate(times[f], point);
    sum += (point.q - values.row(f).transpose()).cwiseAbs2();
  }
  return times.size() ? Eigen::VectorXd((sum / double(times.size())).cwiseSqrt()) : sum;
}

int maxHarmonicsFor(int frames) { return std::min(kMaxHarmonics, (frames - 2 - curveTerms(0)) / 2); }

int harmonicsToFollow(const Eigen::VectorXd& times, const Eigen::MatrixXd& values, double period,
                      const Eigen::VectorXd& tolerance) {
  if (tolerance.size() != values.cols())
    throw std::invalid_argument("harmonicsToFollow: one tolerance per coordinate expected");
  const int most = std::max(kPaperHarmonics, maxHarmonicsFor(int(times.size())));
  for (int h = kPaperHarmonics; h < most; ++h) {
    const Eigen::VectorXd rms = curveFitRms(fitCurves(times, values, period, h), times, values);
    if ((rms.array() <= tolerance.array()).all()) return h;
  }
  return most;
}

}  // namespace rea::elim
