// Trials sharing the model's parameters (Mod 4 over several trials): one problem whose design
// vector holds each trial's own variables and the shared ones once (problem.hpp).
#include "rea/elim/problem.hpp"

#include <stdexcept>

#include "problem_detail.hpp"

namespace rea::elim {

namespace {

/// The trials' residual vectors one after the other.
void stack(const std::vector<Eigen::VectorXd>& parts, Eigen::VectorXd& r) {
  long rows = 0;
  for (const Eigen::VectorXd& x : parts) rows += x.size();
  r.resize(rows);
  rows = 0;
  for (const Eigen::VectorXd& x : parts) {
    r.segment(rows, x.size()) = x;
    rows += x.size();
  }
}

}  // namespace

SharedParameterProblem::SharedParameterProblem(std::vector<const ReaProblem*> trials) : trials_(std::move(trials)) {
  if (trials_.empty()) throw std::invalid_argument("SharedParameterProblem: no trials");
  const DesignLayout& first = trials_[0]->layout();
  shared_count_ = first.paramCount();
  int offset = 0;
  for (size_t k = 0; k < trials_.size(); ++k) {
    const DesignLayout& l = trials_[k]->layout();
    if (l.paramCount() != shared_count_)
      throw std::invalid_argument("SharedParameterProblem: trial " + std::to_string(k + 1) + " has " +
                                  std::to_string(l.paramCount()) + " parameter variables, trial 1 " +
                                  std::to_string(shared_count_));
    for (int i = 0; i < shared_count_; ++i) {
      const DesignVariable &a = first.variables()[first.paramOffset() + i], &b = l.variables()[l.paramOffset() + i];
      if (a.name != b.name || a.initial != b.initial || a.lower != b.lower || a.upper != b.upper)
        throw std::invalid_argument("SharedParameterProblem: parameter variable '" + b.name + "' of trial " +
                                    std::to_string(k + 1) + " differs from trial 1's '" + a.name +
                                    "' (the trials need the same model and Mod 4 options)");
    }
    own_offset_.push_back(offset);
    for (int i = 0; i < l.paramOffset(); ++i) {
      DesignVariable v = l.variables()[i];
      v.name = "trial" + std::to_string(k + 1) + ":" + v.name;
      vars_.push_back(v);
    }
    offset += l.paramOffset();
  }
  shared_offset_ = offset;
  for (int i = 0; i < shared_count_; ++i) vars_.push_back(first.variables()[first.paramOffset() + i]);
}

int SharedParameterProblem::jointIndex(int k, int i) const {
  const int own = trials_[k]->layout().paramOffset();
  return i < own ? own_offset_[k] + i : shared_offset_ + (i - own);
}

Eigen::VectorXd SharedParameterProblem::trialVector(int k, const Eigen::VectorXd& p) const {
  const int N = trials_[k]->layout().size();
  Eigen::VectorXd out(N);
  for (int i = 0; i < N; ++i) out[i] = p[jointIndex(k, i)];
  return out;
}

Eigen::VectorXd SharedParameterProblem::jointVector(const std::vector<Eigen::VectorXd>& pk) const {
  Eigen::VectorXd p(size());
  for (int k = int(trials_.size()) - 1; k >= 0; --k)  // the shared block from trial 1
    for (int i = 0; i < pk[k].size(); ++i) p[jointIndex(k, i)] = pk[k][i];
  return p;
}

void SharedParameterProblem::residuals(const Eigen::VectorXd& p, Eigen::VectorXd& r) const {
  std::vector<Eigen::VectorXd> rk(trials_.size());
  for (size_t k = 0; k < trials_.size(); ++k) trials_[k]->residuals(trialVector(int(k), p), rk[k]);
  stack(rk, r);
}

void SharedParameterProblem::normalEquations(const Eigen::VectorXd& p, Eigen::VectorXd& r, Eigen::MatrixXd& H,
                                             Eigen::VectorXd& g) const {
  const int N = size();
  H.setZero(N, N);
  g.setZero(N);
  std::vector<Eigen::VectorXd> rk(trials_.size());
  for (size_t k = 0; k < trials_.size(); ++k) {
    Eigen::MatrixXd Hk;
    Eigen::VectorXd gk;
    trials_[k]->normalEquations(trialVector(int(k), p), rk[k], Hk, gk);
    std::vector<int> idx(size_t(gk.size()));
    for (int i = 0; i < gk.size(); ++i) idx[size_t(i)] = jointIndex(int(k), i);
    for (int j = 0; j < gk.size(); ++j) {
      g[idx[j]] += gk[j];
      for (int i = 0; i < gk.size(); ++i) H(idx[i], idx[j]) += Hk(i, j);
    }
  }
  stack(rk, r);
}

double SharedParameterProblem::markerRmsMm(const Eigen::VectorXd& r) const {
  double sum = 0.0;
  long count = 0, row = 0;
  for (const ReaProblem* t : trials_) {
    detail::addMarkerSquares(*t, r, row, sum, count);
    row += t->numResiduals();
  }
  return count ? 1000.0 * std::sqrt(sum / count) : 0.0;
}

}  // namespace rea::elim
