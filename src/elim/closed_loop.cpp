#include "rea/elim/closed_loop.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>
#include <Eigen/QR>

namespace rea::elim {

GroundLoads GroundLoads::from(const io::GroundReactions& reactions, const model::Model& model, double t0) {
  GroundLoads out;
  out.times = reactions.times.array() - t0;
  for (const io::AppliedForce& f : reactions.forces) {
    Track track;
    track.name = f.name;
    track.link = f.body;
    track.body = model.link(f.body).body;
    track.force = f.force;
    track.point = f.point;
    track.torque = f.torque.cols() == f.force.cols() ? f.torque : Eigen::Matrix3Xd::Zero(3, f.force.cols());
    out.add(std::move(track));
  }
  return out;
}

void GroundLoads::add(Track track) {
  track.moment_origin.resize(3, track.force.cols());
  for (int s = 0; s < int(track.force.cols()); ++s)
    track.moment_origin.col(s) =
        Eigen::Vector3d(track.point.col(s)).cross(Eigen::Vector3d(track.force.col(s))) + track.torque.col(s);
  tracks.push_back(std::move(track));
}

double GroundLoads::weight(double t, int* i) const {
  const int n = int(times.size());
  *i = 0;
  if (n < 2 || t <= times[0]) return 0.0;
  *i = std::min(int(std::upper_bound(times.data(), times.data() + n, t) - times.data()) - 1, n - 2);
  return std::min(1.0, (t - times[*i]) / (times[*i + 1] - times[*i]));
}

template <class S>
void GroundLoads::at(double t, dynamics::Wrenches<S>& out) const {
  // Force and moment about the origin are interpolated, not force and point: with both moving
  // within a sample (a heel strike) p × f between samples would be quadratic and add an angular
  // impulse no sample holds. The wrench acts at the origin; the root rows see the same load.
  int i = 0;
  const double w = weight(t, &i);
  const int j = std::min(i + 1, int(times.size()) - 1);
  for (size_t k = 0; k < tracks.size(); ++k) {
    const Track& tr = tracks[k];
    dynamics::ExternalWrench<S>& e = out[k];
    e.body = tr.body;
    const Eigen::Vector3d f = (1 - w) * tr.force.col(i) + w * tr.force.col(j);
    const Eigen::Vector3d m = (1 - w) * tr.moment_origin.col(i) + w * tr.moment_origin.col(j);
    e.force = f.cast<S>();
    e.point.setZero();
    e.moment = m.cast<S>();
  }
}

Eigen::Vector3d GroundLoads::pointAt(double t, int k) const {
  int i = 0;
  const double w = weight(t, &i);
  const int j = std::min(i + 1, int(times.size()) - 1);
  return (1 - w) * tracks[k].point.col(i) + w * tracks[k].point.col(j);
}

Eigen::Vector3d GroundLoads::forceAt(double t, int k) const {
  int i = 0;
  const double w = weight(t, &i);
  const int j = std::min(i + 1, int(times.size()) - 1);
  return (1 - w) * tracks[k].force.col(i) + w * tracks[k].force.col(j);
}

Eigen::Vector3d GroundLoads::totalForceAt(double t) const {
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  for (int k = 0; k < int(tracks.size()); ++k) f += forceAt(t, k);
  return f;
}

namespace {

std::string loadName(const GroundLoads::Track& tr) { return tr.name + " on " + tr.link; }

}  // namespace

LoadRegistration LoadRegistration::uniform(const GroundLoads& loads, const Eigen::Vector3d& cop_offset,
                                           double yaw_at_weight, double weight_N) {
  LoadRegistration r;
  for (const GroundLoads::Track& tr : loads.tracks) r.tracks.push_back({cop_offset, yaw_at_weight, loadName(tr)});
  r.weight_N = weight_N;
  return r;
}

double TrackRegistration::tiltDeg(double weight_N) const {
  return weight_N > 0.0 ? std::atan(force_at_weight.norm() / weight_N) * 180.0 / M_PI : 0.0;
}

GroundLoads registeredLoads(const GroundLoads& loads, const LoadRegistration& r) {
  GroundLoads out;
  out.times = loads.times;
  for (size_t k = 0; k < loads.tracks.size(); ++k) {
    GroundLoads::Track tr = loads.tracks[k];
    const TrackRegistration& g = r.tracks.at(k);
    for (int s = 0; s < int(tr.force.cols()); ++s) {
      tr.point.col(s) += g.cop_offset;
      if (r.weight_N <= 0.0) continue;
      const double share = tr.force(1, s) / r.weight_N;
      tr.torque(1, s) += g.yaw_moment_at_weight * share;
      tr.force.col(s) += g.force_at_weight * share;  // acts at the (offset) centre of pressure
    }
    out.add(std::move(tr));
  }
  return out;
}

namespace {

/// The moment a registration (dx, dz, m) adds with force F: d × F = (−dz Fy, dz Fx − dx Fz, dx Fy)
/// for d = (dx, 0, dz), plus m Fy / W about +Y. Columns: dx, dz, m.
Eigen::Matrix3d registrationColumns(const Eigen::Vector3d& F, double weight_N) {
  Eigen::Matrix3d A;
  // The matrix row by row:
  // clang-format off
  A << 0.0, -F.y(), 0.0,
       -F.z(), F.x(), F.y() / weight_N,
       F.y(), 0.0, 0.0;
  // clang-format on
  return A;
}

}  // namespace

LoadRegistration registrationFromMeanResiduals(const GroundLoads& loads, const Eigen::VectorXd& frame_times,
                                               const Eigen::MatrixXd& residual_moments, double weight_N) {
  const int frames = int(frame_times.size());
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (int f = 0; f < frames; ++f) {
    A += registrationColumns(loads.totalForceAt(frame_times[f]), weight_N) / frames;
    b += residual_moments.row(f).transpose() / frames;
  }
  const Eigen::Vector3d x = A.fullPivLu().solve(b);
  return LoadRegistration::uniform(loads, Eigen::Vector3d(x[0], 0.0, x[1]), x[2], weight_N);
}

namespace {

/// The x of A x ≈ b (rows: `per_frame` per frame) whose frame mean holds exactly, C x = d with
/// C, d the means of A's and b's frame blocks, and which among those leaves the least |A x − b|²
/// (x = x_p + N z over C's kernel N; columns the frames cannot tell apart get the minimum norm).
Eigen::VectorXd meanExactLeastSquares(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, int per_frame) {
  const int frames = int(b.size()) / per_frame;
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(per_frame, A.cols());
  Eigen::VectorXd d = Eigen::VectorXd::Zero(per_frame);
  for (int f = 0; f < frames; ++f) {
    C += A.middleRows(per_frame * f, per_frame) / frames;
    d += b.segment(per_frame * f, per_frame) / frames;
  }
  const Eigen::VectorXd xp = C.completeOrthogonalDecomposition().solve(d);
  const Eigen::MatrixXd N = C.fullPivLu().kernel();
  const Eigen::VectorXd z = (A * N).completeOrthogonalDecomposition().solve(b - A * xp);
  return xp + N * z;
}

}  // namespace

LoadRegistration registrationFromResidualSeries(const GroundLoads& loads, const Eigen::VectorXd& frame_times,
                                                const Eigen::MatrixXd& residual_moments, double weight_N) {
  const int frames = int(frame_times.size()), n = int(loads.tracks.size());
  Eigen::MatrixXd A(3 * frames, 3 * n);
  Eigen::VectorXd b(3 * frames);
  for (int f = 0; f < frames; ++f) {
    b.segment<3>(3 * f) = residual_moments.row(f).transpose();
    for (int k = 0; k < n; ++k)
      A.block<3, 3>(3 * f, 3 * k) = registrationColumns(loads.forceAt(frame_times[f], k), weight_N);
  }
  const Eigen::VectorXd x = meanExactLeastSquares(A, b, 3);
  LoadRegistration r;
  r.weight_N = weight_N;
  for (int k = 0; k < n; ++k)
    r.tracks.push_back({Eigen::Vector3d(x[3 * k], 0.0, x[3 * k + 1]), x[3 * k + 2], loadName(loads.tracks[k])});
  return r;
}

LoadRegistration tiltFromResiduals(const GroundLoads& loads, const Eigen::VectorXd& frame_times,
                                   const Eigen::MatrixXd& residual_forces, double weight_N, bool per_track) {
  const int frames = int(frame_times.size()), n = int(loads.tracks.size()), cols = per_track ? n : 1;
  LoadRegistration r = LoadRegistration::uniform(loads, Eigen::Vector3d::Zero(), 0.0, weight_N);
  if (frames == 0 || n == 0 || weight_N <= 0.0) return r;
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(frames, cols);  // s_kf (summed over the tracks for one t shared by all)
  for (int f = 0; f < frames; ++f)
    for (int k = 0; k < n; ++k) S(f, per_track ? k : 0) += loads.forceAt(frame_times[f], k).y() / weight_N;
  for (int axis : {0, 2}) {  // x and z are independent problems with the same columns
    const Eigen::VectorXd t = meanExactLeastSquares(S, residual_forces.col(axis), 1);
    for (int k = 0; k < n; ++k) r.tracks[k].force_at_weight[axis] = t[per_track ? k : 0];
  }
  return r;
}

template <class S>
void reducedRootRows(const ClosedLoopModel& cl, const model::Parameters<S>& params, double t, const VecX<S>& q,
                     const VecX<S>& v, ClosedLoopWork<S>& work) {
  const dynamics::CoordinateReduction& red = cl.reduction;
  red.expandPositions(q, work.q_full);
  red.expandVelocities(v, work.v_full);
  cl.loads.at(t, work.wrenches);
  dynamics::rootRows(*cl.model, params, work.data, work.q_full, work.v_full, cl.gravity, work.wrenches);
  // A_r = A G: G has one entry per full coordinate.
  work.A.setZero();
  for (int i = 0; i < red.nFull(); ++i) work.A.col(red.reducedIndexOf(i)) += red.factorOf(i) * work.data.root_A.col(i);
  work.b = work.data.root_b;
}

template <class S>
void closedLoopAcceleration(const ClosedLoopModel& cl, const model::Parameters<S>& params, double t, const VecX<S>& q,
                            const VecX<S>& v, const CurvePoint& ref, const Eigen::VectorXd& kp,
                            const Eigen::VectorXd& kv, ClosedLoopWork<S>& work, VecX<S>& qdd) {
  reducedRootRows(cl, params, t, q, v, work);
  desiredAccelerations(ref, q, v, kp, kv, qdd);  // Eq. 2
  work.est.any = false;
  if (!cl.estimated.empty()) prepareEstimates(cl.estimated, t, work.est);
  if (work.est.any) {
    work.y = eliminateWithEstimates<S>(work.A, work.b, rootSubspaces(work.data), cl.estimated, work.est, qdd, work.D,
                                       work.F, work.Fw);  // Eq. 1e
  } else {
    work.D.setZero();
    work.F.resize(6, 0);
    work.Fw.setZero();
    work.y = eliminateResiduals<S>(work.A, work.b, qdd);  // Eq. 1
  }
}

void residualLoad(const ClosedLoopWork<double>& work, const VecX<double>& qdd, double* force, double* moment) {
  const Vec6<double> r = work.A * qdd + work.b - work.Fw;
  const Vec6<double> w = dynamics::rootWrench(work.data, r);
  *moment = w.head<3>().norm();
  *force = w.tail<3>().norm();
}

Eigen::MatrixXd motionResidualsAboutCom(const ClosedLoopModel& cl, const TrackedCurves& curves,
                                        const model::Parameters<double>& params, const Eigen::VectorXd& times,
                                        bool with_estimates) {
  ClosedLoopWork<double> work(cl);
  CurvePoint ref(cl.n(), curves.terms());
  Eigen::MatrixXd out(times.size(), 6);
  VecX<double> qdd(cl.n());
  for (int f = 0; f < times.size(); ++f) {
    curves.evaluate(times[f], ref);
    reducedRootRows<double>(cl, params, times[f], ref.q, ref.v, work);
    Vec6<double> r = work.A * ref.a + work.b;
    work.est.any = false;
    if (with_estimates && !cl.estimated.empty()) prepareEstimates(cl.estimated, times[f], work.est);
    if (work.est.any) {
      // The estimated loads take what Eq. 1e gives them for the motion's own accelerations.
      qdd = ref.a;
      eliminateWithEstimates<double>(work.A, work.b, rootSubspaces(work.data), cl.estimated, work.est, qdd, work.D,
                                     work.F, work.Fw);
      r -= work.Fw;
    }
    const Vec6<double> w = dynamics::rootWrench(work.data, r);
    const Vec3<double> c = dynamics::centerOfMass(*cl.model, params, work.data);
    out.block<1, 3>(f, 0) = w.tail<3>().transpose();
    out.block<1, 3>(f, 3) = (w.head<3>() - c.cross(Vec3<double>(w.tail<3>()))).transpose();
  }
  return out;
}

template void GroundLoads::at<double>(double, dynamics::Wrenches<double>&) const;
template void GroundLoads::at<Jet8>(double, dynamics::Wrenches<Jet8>&) const;
template void reducedRootRows<double>(const ClosedLoopModel&, const model::Parameters<double>&, double,
                                      const VecX<double>&, const VecX<double>&, ClosedLoopWork<double>&);
template void reducedRootRows<Jet8>(const ClosedLoopModel&, const model::Parameters<Jet8>&, double, const VecX<Jet8>&,
                                    const VecX<Jet8>&, ClosedLoopWork<Jet8>&);
template void closedLoopAcceleration<double>(const ClosedLoopModel&, const model::Parameters<double>&, double,
                                             const VecX<double>&, const VecX<double>&, const CurvePoint&,
                                             const Eigen::VectorXd&, const Eigen::VectorXd&, ClosedLoopWork<double>&,
                                             VecX<double>&);
template void closedLoopAcceleration<Jet8>(const ClosedLoopModel&, const model::Parameters<Jet8>&, double,
                                           const VecX<Jet8>&, const VecX<Jet8>&, const CurvePoint&,
                                           const Eigen::VectorXd&, const Eigen::VectorXd&, ClosedLoopWork<Jet8>&,
                                           VecX<Jet8>&);

}  // namespace rea::elim
