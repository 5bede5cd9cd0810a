#include "inertial_columns.hpp"

#include <algorithm>

#include "rea/dynamics/algorithms.hpp"

namespace rea::elim::detail {

InertialColumns::InertialColumns(const ClosedLoopModel& cl, const DesignLayout& layout, const Eigen::VectorXd& p)
    : cl_(cl), data_(*cl.model) {
  const int nf = cl.model->nv(), p0 = layout.paramOffset();
  for (int k = 0; k < layout.paramCount(); ++k) {
    const DesignVariable& dv = layout.variables()[p0 + k];
    if (dv.group != VarGroup::Mass && dv.group != VarGroup::Inertia && dv.group != VarGroup::Com) continue;
    const int rel = dv.index - model::Parameters<double>::bodyOffsetFor(nf, 0);
    Var v;
    v.param = k;
    v.body = rel / model::Parameters<double>::kPerBody;
    const int c = rel % model::Parameters<double>::kPerBody;  // 0 mass, 1-3 com, 4-6 diagonal
    v.component = c;
    if (dv.group == VarGroup::Mass) {
      mass_vars_.push_back(int(vars_.size()));
      design_mass_.push_back(p[p0 + k]);
      design_mass_sum_ += p[p0 + k];
    }
    vars_.push_back(v);
    handled_.push_back(k);
    if (bodies_.empty() || bodies_.back() != v.body) bodies_.push_back(v.body);
  }
  std::sort(bodies_.begin(), bodies_.end());
  bodies_.erase(std::unique(bodies_.begin(), bodies_.end()), bodies_.end());
  held_total_ = layout.heldTotalMass();
  dtau_.resize(6, 7);
  dMy_full_.resize(nf, 7);
  dMy_.resize(cl.n(), 7);
  cols_.resize(cl.n(), 7 * nf);
}

void InertialColumns::fill(const model::Parameters<double>& params, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                           const Eigen::VectorXd& qdd, const Vec6<double>& y, const Eigen::MatrixXd& P,
                           const Eigen::Matrix<double, Eigen::Dynamic, 6>& Aplus, Eigen::MatrixXd& Fpi) {
  if (vars_.empty()) return;
  const model::Model& model = *cl_.model;
  const dynamics::CoordinateReduction& red = cl_.reduction;
  red.expandPositions(q, q_full_);
  red.expandVelocities(v, v_full_);
  red.expandVelocities(qdd, a_full_);  // G q̈_r: the map of accelerations is G too
  static const dynamics::Wrenches<double> kNoLoads;
  dynamics::inverseDynamics(model, params, data_, q_full_, v_full_, a_full_, cl_.gravity, kNoLoads);
  for (int b : bodies_) {
    // Σ_i S_i y_i over the root rows that see body b: all six, except for a root-chain link.
    Vec6<double> a_root = Vec6<double>::Zero();
    for (int j = 0; j < 6 && j <= b; ++j) a_root += data_.Sw[j] * y[j];
    // The body's spatial force and I_b a_root, Jets over its (m, c, Ixx, Iyy, Izz).
    const model::BodyInertia<double>& bi = params.bodies[b];
    Jet8 m(bi.mass, 0);
    Vec3<Jet8> c;
    Mat3<Jet8> I = bi.inertia.cast<Jet8>();
    for (int k = 0; k < 3; ++k) {
      c[k] = Jet8(bi.com[k], 1 + k);
      I(k, k) = Jet8(bi.inertia(k, k), 4 + k);
    }
    model::BodyInertia<Jet8> jb;
    jb.set(m, c, I);
    Se3<Jet8> X;
    X.R = data_.oMi[b].R.cast<Jet8>();
    X.p = data_.oMi[b].p.cast<Jet8>();
    const SpatialInertia<Jet8> Iw = actInertia(X, jb.spatial);
    const Vec6<Jet8> vb = data_.v[b].cast<Jet8>(), ab = data_.a[b].cast<Jet8>();
    const Vec6<Jet8> f = mulInertia(Iw, ab) + crossForce(vb, mulInertia(Iw, vb));
    const Vec6<Jet8> g = mulInertia(Iw, Vec6<Jet8>(a_root.cast<Jet8>()));
    Eigen::Matrix<double, 6, 7> df, dg;
    for (int r = 0; r < 6; ++r)
      for (int k = 0; k < 7; ++k) {
        df(r, k) = f[r].v[k];
        dg(r, k) = g[r].v[k];
      }
    // Only the rows of b's ancestors (and b) see its force.
    dtau_.setZero();
    dMy_full_.setZero();
    for (int j = b; j >= 0; j = model.joints[j].parent) {
      dMy_full_.row(j) = data_.Sw[j].transpose() * dg;
      if (j < 6) dtau_.row(j) = data_.Sw[j].transpose() * df;
    }
    dMy_.setZero();
    for (int i = 0; i < red.nFull(); ++i) dMy_.row(red.reducedIndexOf(i)) += red.factorOf(i) * dMy_full_.row(i);
    cols_.middleCols(7 * b, 7).noalias() = -P * dMy_;
    cols_.middleCols(7 * b, 7).noalias() -= Aplus * dtau_;
  }
  for (const Var& var : vars_) Fpi.col(var.param) = cols_.col(7 * var.body + var.component);
  if (held_total_ > 0.0 && !mass_vars_.empty()) {
    // Design masses reach the dynamics as m_i = d_i M / Σd: ∂m_i/∂d_j = (M/Σd)(δ_ij − m_i/M).
    Eigen::VectorXd weighted = Eigen::VectorXd::Zero(Fpi.rows());
    for (int vi : mass_vars_) weighted += Fpi.col(vars_[vi].param) * (params.bodies[vars_[vi].body].mass / held_total_);
    const double s = held_total_ / design_mass_sum_;
    for (int vi : mass_vars_) Fpi.col(vars_[vi].param) = s * (Fpi.col(vars_[vi].param) - weighted);
  }
}

}  // namespace rea::elim::detail
