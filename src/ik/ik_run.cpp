#include "rea/ik/ik_run.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "rea/io/atomic_file.hpp"
#include "rea/io/storage.hpp"
#include "rea/io/trc.hpp"
#include "rea/dynamics/algorithms.hpp"

namespace rea::prep {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

bool inGroup(const std::string& marker_group, const std::string& group) {
  if (group == "all") return true;
  if (group == "leg")
    return marker_group == "pelvis" || marker_group == "thigh" || marker_group == "shank" || marker_group == "foot";
  return marker_group == group;
}

ErrorStats statsOfColumns(const Eigen::MatrixXd& errors, const std::vector<int>& columns) {
  ErrorStats s;
  double sum = 0.0;
  for (int f = 0; f < errors.rows(); ++f) {
    double frame_sum = 0.0;
    int frame_n = 0;
    for (int c : columns) {
      const double e = errors(f, c);
      if (std::isnan(e)) continue;
      frame_sum += e * e;
      ++frame_n;
      s.max = std::max(s.max, e);
    }
    sum += frame_sum;
    s.samples += frame_n;
    if (frame_n) s.worst_frame_rms = std::max(s.worst_frame_rms, std::sqrt(frame_sum / frame_n));
  }
  s.rms = s.samples ? std::sqrt(sum / s.samples) : 0.0;
  return s;
}

}  // namespace

IkSequence solveSequence(const FrameIk& ik, const io::MarkerTable& table) { return solveSequence(ik, table, nullptr); }

IkSequence solveSequence(const FrameIk& ik, const io::MarkerTable& table, const IkSequence* warm) {
  IkSequence seq;
  const model::Model& model = ik.model();
  for (const model::Joint& j : model.joints) {
    seq.coordinates.push_back(j.name);
    seq.rotational.push_back(j.type == model::JointType::Revolute);
  }
  for (const IkMarker& m : ik.markers()) {
    seq.markers.push_back(m.name);
    seq.groups.push_back(m.group);
  }
  const int frames = table.numFrames(), nm = int(seq.markers.size());
  seq.times = table.times;
  seq.q.resize(frames, model.nv());
  seq.errors.resize(frames, nm);
  seq.model_markers.resize(frames, 3 * nm);
  const bool warm_start = warm && warm->q.rows() == frames && warm->q.cols() == model.nv();
  VecX<double> q;
  for (int f = 0; f < frames; ++f) {
    if (warm_start) q = warm->q.row(f).transpose();
    const IkFrameResult r =
        f == 0 && !warm_start ? ik.solveFromScratch(table.frames[f], q) : ik.solve(table.frames[f], q);
    seq.unconverged_frames += !r.converged;
    seq.q.row(f) = q.transpose();
    for (int m = 0; m < nm; ++m) seq.errors(f, m) = r.errors[m];
    const Eigen::Matrix3Xd mm = ik.modelMarkers(q);
    seq.model_markers.row(f) = Eigen::Map<const Eigen::RowVectorXd>(mm.data(), 3 * nm);
  }
  return seq;
}

IkSequence errorsAgainst(const IkSequence& seq, const io::MarkerTable& table) {
  if (table.numFrames() != seq.errors.rows())
    throw model::ModelError("IK errors: " + std::to_string(table.numFrames()) + " reference frames for " +
                            std::to_string(seq.errors.rows()) + " solved frames");
  IkSequence out = seq;
  for (size_t m = 0; m < seq.markers.size(); ++m) {
    const int column = table.markerIndex(seq.markers[m]);
    for (int f = 0; f < table.numFrames(); ++f) {
      const Vec3<double> model_marker = seq.model_markers.block<1, 3>(f, 3 * long(m)).transpose();
      out.errors(f, long(m)) = column < 0 ? kNaN : (model_marker - table.frames[f].col(column)).norm();
    }
  }
  return out;
}

std::vector<std::string> reportGroups() { return {"pelvis", "thigh", "shank", "foot", "arm", "trunk", "leg", "all"}; }

ErrorStats groupStats(const IkSequence& seq, const std::string& group) {
  std::vector<int> cols;
  for (size_t m = 0; m < seq.markers.size(); ++m)
    if (inGroup(seq.groups[m], group)) cols.push_back(int(m));
  return statsOfColumns(seq.errors, cols);
}

ErrorStats markerStats(const IkSequence& seq, const std::vector<std::string>& names) {
  std::vector<int> cols;
  for (size_t m = 0; m < seq.markers.size(); ++m)
    for (const auto& n : names)
      if (seq.markers[m] == n) cols.push_back(int(m));
  return statsOfColumns(seq.errors, cols);
}

ErrorStats statsOf(const Eigen::MatrixXd& errors) {
  std::vector<int> cols(errors.cols());
  for (int c = 0; c < errors.cols(); ++c) cols[c] = c;
  return statsOfColumns(errors, cols);
}

Eigen::MatrixXd freeBodyErrors(const FrameIk& ik, const io::MarkerTable& table, const std::vector<std::string>& names) {
  std::vector<const IkMarker*> cluster;
  for (const auto& n : names)
    for (const IkMarker& m : ik.markers())
      if (m.name == n) cluster.push_back(&m);
  if (cluster.size() != names.size() || cluster.size() < 3)
    throw model::ModelError("free-body fit: needs at least 3 tracked markers, all of them tracked");
  for (const IkMarker* m : cluster)
    if (m->body != cluster[0]->body)
      throw model::ModelError("free-body fit: markers " + names.front() + " and " + m->name +
                              " are on different bodies");
  Eigen::MatrixXd errors = Eigen::MatrixXd::Constant(table.numFrames(), int(cluster.size()), kNaN);
  for (int f = 0; f < table.numFrames(); ++f) {
    std::vector<Vec3<double>> local, measured;
    std::vector<int> which;
    for (size_t k = 0; k < cluster.size(); ++k) {
      const Vec3<double> x = table.frames[f].col(cluster[k]->trial_index);
      if (!x.allFinite()) continue;
      local.push_back(cluster[k]->offset);
      measured.push_back(x);
      which.push_back(int(k));
    }
    const RigidFit fit = fitRigidBody(local, measured);
    if (!fit.ok) continue;
    for (size_t k = 0; k < which.size(); ++k) errors(f, which[k]) = fit.errors[k];
  }
  return errors;
}

model::MarkerSet refineMarkerOffsets(const model::Model& model, const model::MarkerSet& set, const IkSequence& seq,
                                     const io::MarkerTable& table, const std::vector<std::string>& names) {
  struct Refined {
    int k, column;
    const model::LinkFrame* link;
    Vec3<double> sum = Vec3<double>::Zero();
    int n = 0;
  };
  std::vector<Refined> todo;
  for (const std::string& name : names) {
    const int k = set.find(name), column = table.markerIndex(name);
    if (k < 0) throw model::ModelError(set.source + ": no marker '" + name + "' to refine");
    if (column >= 0) todo.push_back({k, column, &model.link(set.markers[k].body)});
  }  // markers this trial does not measure keep their offsets
  dynamics::Data<double> data(model);
  for (int f = 0; f < seq.q.rows(); ++f) {
    dynamics::forwardKinematics(model, model.parameters, data, VecX<double>(seq.q.row(f).transpose()));
    for (Refined& r : todo) {
      const Vec3<double> x = table.frames[f].col(r.column);
      if (!x.allFinite()) continue;
      const Se3<double>& X = data.oMi[r.link->body];
      r.sum += X.R.transpose() * (x - X.p);
      ++r.n;
    }
  }
  model::MarkerSet out = set;
  for (const Refined& r : todo)
    if (r.n > 0)  // body frame -> link frame (identity unless the link was merged)
      out.markers[r.k].offset = r.link->pose_in_body.R.transpose() * (r.sum / r.n - r.link->pose_in_body.p);
  return out;
}

void writeIkMot(const IkSequence& seq, const std::string& path, const std::string& program) {
  io::Storage st;
  st.name = program;
  st.labels = seq.coordinates;
  st.time = seq.times;
  st.data = seq.q;
  for (size_t c = 0; c < seq.coordinates.size(); ++c)
    if (seq.rotational[c]) st.data.col(c) *= 180.0 / M_PI;
  st.inDegrees = true;
  st.inDegreesGiven = true;
  io::writeStorage(path, st);
}

void writeIkErrorsCsv(const IkSequence& seq, const std::string& path) {
  std::vector<std::string> header = {"time"};
  for (const auto& m : seq.markers) header.push_back(m + "_mm");
  header.push_back("frame_rms_mm");
  header.push_back("frame_max_mm");
  Eigen::MatrixXd out(seq.errors.rows(), seq.errors.cols() + 3);
  out.col(0) = seq.times;
  for (int f = 0; f < seq.errors.rows(); ++f) {
    const ErrorStats s = statsOf(seq.errors.row(f));
    out.block(f, 1, 1, seq.errors.cols()) = 1000.0 * seq.errors.row(f);
    out(f, seq.errors.cols() + 1) = 1000.0 * s.rms;
    out(f, seq.errors.cols() + 2) = 1000.0 * s.max;
  }
  io::writeCsv(path, header, out, 8);
}

void writeModelMarkersTrc(const IkSequence& seq, double rate, const std::string& path) {
  io::MarkerTable t;
  t.names = seq.markers;
  t.times = seq.times;
  t.rate = rate;
  t.sourceUnits = "mm";
  for (int f = 0; f < seq.model_markers.rows(); ++f)
    t.frames.push_back(
        Eigen::Map<const Eigen::Matrix3Xd>(seq.model_markers.row(f).eval().data(), 3, int(seq.markers.size())));
  io::writeTrc(path, t);
}

void fillUnobservedCoordinates(const model::Model& model, Eigen::MatrixXd& q, std::vector<std::string>& warnings) {
  const int frames = int(q.rows());
  for (int j = 0; j < q.cols(); ++j) {
    std::vector<int> known;
    for (int f = 0; f < frames; ++f)
      if (std::isfinite(q(f, j))) known.push_back(f);
    if (int(known.size()) == frames) continue;
    const std::string& name = model.joints[j].name;
    if (known.empty()) {
      q.col(j).setZero();
      warnings.push_back("initial motion: coordinate '" + name +
                         "' has no value in the window (no marker observes it): held at 0");
      continue;
    }
    for (int f = 0; f < frames; ++f) {
      if (std::isfinite(q(f, j))) continue;
      const auto next = std::lower_bound(known.begin(), known.end(), f);
      if (next == known.begin())
        q(f, j) = q(*next, j);
      else if (next == known.end())
        q(f, j) = q(known.back(), j);
      else {
        const int a = *(next - 1), b = *next;
        q(f, j) = q(a, j) + (q(b, j) - q(a, j)) * double(f - a) / double(b - a);
      }
    }
    warnings.push_back("initial motion: coordinate '" + name + "' has no value at " +
                       std::to_string(frames - int(known.size())) + " of " + std::to_string(frames) +
                       " frames: bridged linearly");
  }
}

}  // namespace rea::prep
