// Coupled coordinates: q_dep = multiplier * q_ind + offset (URDF <mimic>). With the constant
// map q̇ = G q̇_r, the reduced equations are Gᵀ M G q̈_r + Gᵀ bias = Gᵀ τ (no Ġ term since G is
// constant): the paper's 2BJM-D, whose thoracic joints repeat the lumbar ones.
#pragma once

#include <string>
#include <vector>

#include "rea/dynamics/spatial.hpp"
#include "rea/model/model.hpp"

namespace rea::dynamics {

class CoordinateReduction {
 public:
  explicit CoordinateReduction(const model::Model& model) : n_full_(model.nv()) {
    reduced_of_.assign(n_full_, -1);
    factor_.assign(n_full_, 1.0);
    offset_.assign(n_full_, 0.0);
    for (const model::Coupling& c : model.couplings) {
      factor_[c.dependent] = c.multiplier;
      offset_[c.dependent] = c.offset;
    }
    std::vector<bool> dependent(n_full_, false);
    for (const model::Coupling& c : model.couplings) dependent[c.dependent] = true;
    for (int i = 0; i < n_full_; ++i)
      if (!dependent[i]) {
        reduced_of_[i] = int(independent_.size());
        independent_.push_back(i);
      }
    for (const model::Coupling& c : model.couplings) reduced_of_[c.dependent] = reduced_of_[c.independent];
  }

  int nFull() const { return n_full_; }
  int nReduced() const { return int(independent_.size()); }
  /// Full-model index of each reduced coordinate.
  const std::vector<int>& independent() const { return independent_; }
  /// The reduced coordinate that full coordinate i follows, and the factor it follows it with.
  int reducedIndexOf(int i) const { return reduced_of_[i]; }
  double factorOf(int i) const { return factor_[i]; }

  template <class S>
  void expandPositions(const VecX<S>& q_reduced, VecX<S>& q) const {
    q.resize(n_full_);
    for (int i = 0; i < n_full_; ++i) q[i] = factor_[i] * q_reduced[reduced_of_[i]] + offset_[i];
  }

  template <class S>
  void expandVelocities(const VecX<S>& qd_reduced, VecX<S>& qd) const {
    qd.resize(n_full_);
    for (int i = 0; i < n_full_; ++i) qd[i] = factor_[i] * qd_reduced[reduced_of_[i]];
  }

  /// M_r = Gᵀ M G, accumulated entry by entry (G has one nonzero per row).
  template <class S>
  void reduceMatrix(const MatX<S>& M, MatX<S>& M_reduced) const {
    M_reduced.setZero(nReduced(), nReduced());
    for (int j = 0; j < n_full_; ++j)
      for (int i = 0; i < n_full_; ++i) M_reduced(reduced_of_[i], reduced_of_[j]) += factor_[i] * factor_[j] * M(i, j);
  }

  /// b_r = Gᵀ b.
  template <class S>
  void reduceVector(const VecX<S>& b, VecX<S>& b_reduced) const {
    b_reduced.setZero(nReduced());
    for (int i = 0; i < n_full_; ++i) b_reduced[reduced_of_[i]] += factor_[i] * b[i];
  }

  /// The n_full x n_reduced map G itself (for tests and reports).
  MatX<double> matrixG() const {
    MatX<double> G = MatX<double>::Zero(n_full_, nReduced());
    for (int i = 0; i < n_full_; ++i) G(i, reduced_of_[i]) = factor_[i];
    return G;
  }

 private:
  int n_full_;
  std::vector<int> independent_;
  std::vector<int> reduced_of_;
  std::vector<double> factor_;
  std::vector<double> offset_;
};

}  // namespace rea::dynamics
