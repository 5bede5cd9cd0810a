#include "rea/elim/segment_frames.hpp"

#include <Eigen/Geometry>

#include "rea/dynamics/algorithms.hpp"
#include "rea/model/osim_writer.hpp"

namespace rea::elim {

io::Storage segmentFrames(const model::Model& model, const model::Parameters<double>& params,
                          const Eigen::VectorXd& times, const Eigen::MatrixXd& q) {
  io::Storage s;
  s.name = "segment frames";
  for (const model::Joint& j : model.joints)
    for (const char* c : {"_x", "_y", "_z", "_qw", "_qx", "_qy", "_qz"}) s.labels.push_back(j.child_link + c);
  s.time = times;
  s.data.resize(q.rows(), Eigen::Index(s.labels.size()));
  dynamics::Data<double> data(model);
  for (Eigen::Index f = 0; f < q.rows(); ++f) {
    dynamics::forwardKinematics<double>(model, params, data, q.row(f).transpose());
    for (int i = 0; i < model.nv(); ++i) {
      const Eigen::Quaterniond r(data.oMi[size_t(i)].R);
      s.data.row(f).segment<7>(7 * i) << data.oMi[size_t(i)].p.transpose(), r.w(), r.x(), r.y(), r.z();
    }
  }
  return s;
}

std::vector<SegmentShape> segmentShapes(const model::Model& model, const model::Parameters<double>& params) {
  std::vector<SegmentShape> out;
  for (int i = 0; i < model.nv(); ++i) {
    SegmentShape sh;
    sh.link = model.joints[size_t(i)].child_link;
    sh.parent = model.joints[size_t(i)].parent;
    const model::BodyInertia<double>& b = params.bodies[size_t(i)];
    sh.mass = b.mass;
    if (b.mass > 0.0) {
      const model::DisplayEllipsoid e = model::displayEllipsoid(b);
      sh.centre = b.com;
      sh.semi_axes = e.axes * e.radii.asDiagonal();
    }
    out.push_back(sh);
  }
  return out;
}

}  // namespace rea::elim
