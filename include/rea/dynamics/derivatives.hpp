// Analytic derivatives of the whole-body spatial force with respect to the joint values and
// velocities, in the world-frame form of Carpentier & Mansard (2018, "Analytical derivatives of
// rigid body dynamics algorithms"): moving q_k displaces the subtree of joint k rigidly by the
// screw S_k, so every quantity attached to that subtree changes by a cross product with S_k.
// The REA's stage derivatives use these instead of Jet passes through the root rows.
#pragma once

#include <vector>

#include "rea/dynamics/data.hpp"
#include "rea/dynamics/spatial.hpp"
#include "rea/model/model.hpp"

namespace rea::dynamics {

template <class S>
using Mat6 = Eigen::Matrix<S, 6, 6>;

/// Results and workspace of wholeBodyForceDerivatives, sized once per model.
template <class S>
struct WholeBodyForceDerivatives {
  std::vector<Vec6<S>> v, a;  ///< body velocity and acceleration (with q̈, gravity as base acceleration)
  std::vector<Vec6<S>> F;     ///< subtree sums of f_i = I_i a_i + v_i ×* I_i v_i
  std::vector<Vec6<S>> h;     ///< subtree sums of the momenta I_i v_i
  std::vector<Mat6<S>> B;     ///< subtree sums of I_i [v_i ×]
  std::vector<Vec6<S>> YS;    ///< Ycrb_j S_j
  std::vector<Vec6<S>> z, w;  ///< per joint k: S_k × y and S_k ×* Ycrb_k y − Ycrb_k (S_k × y)
  Eigen::Matrix<S, 6, Eigen::Dynamic> dF_dq, dF_dv;  ///< 6 x nv: ∂F/∂q, ∂F/∂q̇ (q̈ held)
  MatX<S> dAty_dq;  ///< nv x nv: ∂(A'ᵀ y)_j / ∂q_k, where A' q̈ is F's part linear in q̈
  Vec6<S> a0;       ///< the base acceleration (gravity)

  explicit WholeBodyForceDerivatives(int n)
      : v(n), a(n), F(n), h(n), B(n), YS(n), z(n), w(n), dF_dq(6, n), dF_dv(6, n), dAty_dq(n, n) {}
};

namespace detail {

/// The 6 x 6 matrix of mulInertia: [I, [h×]; −[h×], m 1].
template <class S>
inline Mat6<S> inertiaMatrix(const SpatialInertia<S>& I) {
  Mat6<S> M;
  M.template topLeftCorner<3, 3>() = I.I;
  M.template topRightCorner<3, 3>() = skew(I.h);
  M.template bottomLeftCorner<3, 3>() = -skew(I.h);
  M.template bottomRightCorner<3, 3>() = I.m * Mat3<S>::Identity();
  return M;
}

/// The 6 x 6 matrix of crossMotion(v, ·): [[ω×], 0; [u×], [ω×]].
template <class S>
inline Mat6<S> motionCrossMatrix(const Vec6<S>& v) {
  Mat6<S> X = Mat6<S>::Zero();
  const Mat3<S> w = skew(Vec3<S>(v.template head<3>()));
  X.template topLeftCorner<3, 3>() = w;
  X.template bottomRightCorner<3, 3>() = w;
  X.template bottomLeftCorner<3, 3>() = skew(Vec3<S>(v.template tail<3>()));
  return X;
}

/// Whether joint a is joint j or one of its ancestors.
inline bool isAncestorOrSelf(const model::Model& model, int a, int j) {
  for (; j >= 0; j = model.joints[j].parent)
    if (j == a) return true;
  return false;
}

/// ∂F for a rigid displacement of joint k's subtree by the world screw ξ (ξ = S_k: a change of
/// q_k), after the sweeps of wholeBodyForceDerivatives.
template <class S>
inline Vec6<S> subtreeForceDerivative(const model::Model& model, const Data<S>& data,
                                      const WholeBodyForceDerivatives<S>& wb, int k, const Vec6<S>& xi) {
  const int parent = model.joints[k].parent;
  const Vec6<S> vl = parent >= 0 ? wb.v[parent] : Vec6<S>::Zero();
  const Vec6<S> al = parent >= 0 ? wb.a[parent] : wb.a0;
  const Vec6<S> c = -crossMotion(xi, vl), d = -crossMotion(xi, al);
  return crossForce(xi, wb.F[k]) + mulInertia(data.Ycrb[k], Vec6<S>(d - crossMotion(c, vl))) -
         (wb.B[k] + wb.B[k].transpose()) * c + crossForce(c, wb.h[k]);
}

}  // namespace detail

/// F(q, q̇, q̈) = Σ_i (I_i a_i + v_i ×* I_i v_i), the spatial force (world frame, about the world
/// origin) that the whole body's motion under gravity needs; the six root equations are its
/// components along the root joints' axes, so with a massless root chain the root rows are
/// A q̈ + b = St (F − F_ext), St's rows S_0ᵀ…S_5ᵀ, and A = St A' with A'[:, j] = Ycrb_j S_j.
/// Fills ∂F/∂q_k and ∂F/∂q̇_k with q̈ held (k over every joint), and ∂(A'ᵀ y)/∂q for a fixed
/// spatial motion y. With c = −S_k × v_λ, d = −S_k × a_λ (λ: joint k's parent body) and the
/// subtree sums F_k, h_k, B_k = Σ I_i [v_i×] (so Σ [v_i×*] I_i = −B_kᵀ):
///   ∂F/∂q_k = S_k ×* F_k + Ycrb_k (d − c × v_λ) − (B_k + B_kᵀ) c + c ×* h_k,
///   ∂F/∂q̇_k = −(B_k + B_kᵀ) S_k − 2 Ycrb_k (S_k × v_λ) + S_k ×* h_k;
///   ∂(A'ᵀy)_j/∂q_k = −(Ycrb_j S_j)·(S_k × y) for k an ancestor of j or j itself,
///                    S_j · (S_k ×* (Ycrb_k y) − Ycrb_k (S_k × y)) for k a descendant of j.
/// Reads data.Sw, data.Iw, data.Ycrb (forwardKinematics and the composite inertias, as
/// rootRows leaves them); qd and qdd are full-model vectors.
template <class S>
void wholeBodyForceDerivatives(const model::Model& model, const Data<S>& data, const VecX<S>& qd, const VecX<S>& qdd,
                               const Vec3<double>& gravity, const Vec6<S>& y, WholeBodyForceDerivatives<S>& out) {
  const int n = model.nv();
  Vec6<S>& a0 = out.a0;
  a0.setZero();
  a0.template tail<3>() = -gravity.template cast<S>();
  for (int i = 0; i < n; ++i) {
    const int parent = model.joints[i].parent;
    const Vec6<S> vJ = data.Sw[i] * qd[i];
    out.v[i] = parent >= 0 ? Vec6<S>(out.v[parent] + vJ) : vJ;
    out.a[i] = (parent >= 0 ? out.a[parent] : a0) + crossMotion(out.v[i], vJ) + data.Sw[i] * qdd[i];
    out.h[i] = mulInertia(data.Iw[i], out.v[i]);
    out.F[i] = mulInertia(data.Iw[i], out.a[i]) + crossForce(out.v[i], out.h[i]);
    out.B[i].noalias() = detail::inertiaMatrix(data.Iw[i]) * detail::motionCrossMatrix(out.v[i]);
  }
  for (int i = n - 1; i >= 0; --i) {
    const int parent = model.joints[i].parent;
    if (parent < 0) continue;
    out.F[parent] += out.F[i];
    out.h[parent] += out.h[i];
    out.B[parent] += out.B[i];
  }
  for (int k = 0; k < n; ++k) {
    const int parent = model.joints[k].parent;
    const Vec6<S>& Sk = data.Sw[k];
    const Vec6<S> vl = parent >= 0 ? out.v[parent] : Vec6<S>::Zero();
    out.dF_dq.col(k) = detail::subtreeForceDerivative(model, data, out, k, Sk);
    out.dF_dv.col(k) = -(out.B[k] + out.B[k].transpose()) * Sk - S(2) * mulInertia(data.Ycrb[k], crossMotion(Sk, vl)) +
                       crossForce(Sk, out.h[k]);
    out.YS[k] = mulInertia(data.Ycrb[k], Sk);
    out.z[k] = crossMotion(Sk, y);
    out.w[k] = crossForce(Sk, mulInertia(data.Ycrb[k], y)) - mulInertia(data.Ycrb[k], out.z[k]);
  }
  out.dAty_dq.setZero();
  for (int j = 0; j < n; ++j) {
    for (int k = j; k >= 0; k = model.joints[k].parent) out.dAty_dq(j, k) = -out.YS[j].dot(out.z[k]);
    for (int k = model.joints[j].parent; k >= 0; k = model.joints[k].parent)
      out.dAty_dq(k, j) = data.Sw[k].dot(out.w[j]);
  }
}

/// ∂F and ∂(A'ᵀy) (nv entries) for a rigid displacement of joint k's subtree by the world screw
/// ξ — what moving joint k's placement in its parent does (Mod 4's joint positions and
/// orientations): the formulas of wholeBodyForceDerivatives with S_k replaced by ξ, which now
/// moves S_k itself too. Call after wholeBodyForceDerivatives at the same state and y.
template <class S>
void subtreeDisplacementDerivatives(const model::Model& model, const Data<S>& data,
                                    const WholeBodyForceDerivatives<S>& wb, int k, const Vec6<S>& xi, const Vec6<S>& y,
                                    Vec6<S>& dF, VecX<S>& dAty) {
  dF = detail::subtreeForceDerivative(model, data, wb, k, xi);
  const Vec6<S> z = crossMotion(xi, y);
  const Vec6<S> w = crossForce(xi, mulInertia(data.Ycrb[k], y)) - mulInertia(data.Ycrb[k], z);
  dAty.setZero(model.nv());
  for (int j = k; j < model.nv(); ++j)
    if (detail::isAncestorOrSelf(model, k, j)) dAty[j] = -wb.YS[j].dot(z);
  for (int a = model.joints[k].parent; a >= 0; a = model.joints[a].parent) dAty[a] = data.Sw[a].dot(w);
}

/// The world screw by which a unit change of joint k's placement parameter m displaces the
/// joint's subtree, after forwardKinematics: m = 0–2 the origin's xyz in the parent frame (a
/// translation along the parent's axis m), m = 3–5 URDF roll, pitch, yaw (R = Rz Ry Rx: a
/// rotation about Rz Ry x̂, Rz ŷ or ẑ in the parent frame, through the joint origin).
template <class S>
Vec6<S> placementScrew(const model::Model& model, const model::Parameters<S>& params, const Data<S>& data, int k,
                       int m) {
  using std::cos;
  using std::sin;
  const int parent = model.joints[k].parent;
  const Mat3<S> R = parent >= 0 ? data.oMi[parent].R : Mat3<S>::Identity();
  const Vec3<S> p = parent >= 0 ? data.oMi[parent].p : Vec3<S>::Zero();
  const model::JointPlacement<S>& P = params.joints[k];
  Vec6<S> xi = Vec6<S>::Zero();
  if (m < 3) {
    xi.template tail<3>() = R.col(m);
    return xi;
  }
  const S pitch = P.rpy[1], yaw = P.rpy[2];
  Vec3<S> local;
  if (m == 3)
    local << cos(yaw) * cos(pitch), sin(yaw) * cos(pitch), -sin(pitch);
  else if (m == 4)
    local << -sin(yaw), cos(yaw), S(0);
  else
    local << S(0), S(0), S(1);
  const Vec3<S> w = R * local, origin = p + R * P.xyz;
  xi.template head<3>() = w;
  xi.template tail<3>() = origin.cross(w);
  return xi;
}

/// True if the first five bodies (the root chain's virtual links) carry no inertia: then each
/// of the six root rows is St times the whole-body force, as wholeBodyForceDerivatives assumes.
template <class S>
bool rootChainIsMassless(const Data<S>& data) {
  for (int i = 0; i < 5; ++i) {
    const SpatialInertia<S>& I = data.Iw[i];
    if (I.m != S(0) || !I.h.isZero(0) || !I.I.isZero(0)) return false;
  }
  return true;
}

}  // namespace rea::dynamics
