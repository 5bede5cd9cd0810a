#include "rea/trial/rigid_fit.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <limits>

namespace rea::prep {

RigidFit fitRigidBody(const std::vector<Vec3<double>>& local, const std::vector<Vec3<double>>& measured) {
  RigidFit fit;
  const size_t n = local.size();
  fit.errors.assign(n, std::numeric_limits<double>::quiet_NaN());
  if (n < 3 || measured.size() != n) return fit;
  Vec3<double> lc = Vec3<double>::Zero(), mc = Vec3<double>::Zero();
  for (size_t i = 0; i < n; ++i) {
    lc += local[i] / double(n);
    mc += measured[i] / double(n);
  }
  Mat3<double> H = Mat3<double>::Zero(), spread = Mat3<double>::Zero();
  for (size_t i = 0; i < n; ++i) {
    H += (local[i] - lc) * (measured[i] - mc).transpose();
    spread += (local[i] - lc) * (local[i] - lc).transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Mat3<double>> eig(spread);
  if (eig.eigenvalues()(1) <= 1e-12 * std::max(1e-30, eig.eigenvalues()(2))) return fit;  // collinear
  const Eigen::JacobiSVD<Mat3<double>> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3<double> D = Mat3<double>::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  fit.R = svd.matrixV() * D * svd.matrixU().transpose();
  fit.p = mc - fit.R * lc;
  for (size_t i = 0; i < n; ++i) fit.errors[i] = (fit.R * local[i] + fit.p - measured[i]).norm();
  fit.ok = true;
  return fit;
}

}  // namespace rea::prep
