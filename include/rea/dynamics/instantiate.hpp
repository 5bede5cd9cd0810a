// The scalar types the library compiles once (src/dynamics/instantiate.cpp), so users of these
// types do not pay the templates' compile time again.
#pragma once

#include <ceres/jet.h>

#define REA_DYNAMICS_INSTANTIATE(PREFIX, S)                                                                        \
  PREFIX void forwardKinematics<S>(const model::Model&, const model::Parameters<S>&, Data<S>&, VecIn<S>);          \
  PREFIX Vec3<S> pointPosition<S>(const Data<S>&, int, const Vec3<S>&);                                            \
  PREFIX void pointJacobian<S>(const model::Model&, const Data<S>&, int, const Vec3<S>&,                           \
                               Eigen::Matrix<S, 3, Eigen::Dynamic>&);                                              \
  PREFIX void crba<S>(const model::Model&, const model::Parameters<S>&, Data<S>&, VecIn<S>);                       \
  PREFIX void bias<S>(const model::Model&, const model::Parameters<S>&, Data<S>&, VecIn<S>, VecIn<S>,              \
                      const Vec3<double>&);                                                                        \
  PREFIX void massMatrixAndBias<S>(const model::Model&, const model::Parameters<S>&, Data<S>&, VecIn<S>, VecIn<S>, \
                                   const Vec3<double>&);                                                           \
  PREFIX void inverseDynamics<S>(const model::Model&, const model::Parameters<S>&, Data<S>&, VecIn<S>, VecIn<S>,   \
                                 VecIn<S>, const Vec3<double>&, const Wrenches<S>&);                               \
  PREFIX void externalGeneralizedForces<S>(const model::Model&, Data<S>&, const Wrenches<S>&);                     \
  PREFIX void rootRows<S>(const model::Model&, const model::Parameters<S>&, Data<S>&, VecIn<S>, VecIn<S>,          \
                          const Vec3<double>&, const Wrenches<S>&);                                                \
  PREFIX Vec6<S> rootWrench<S>(const Data<S>&, const Vec6<S>&);                                                    \
  PREFIX Vec6<S> momentum<S>(const model::Model&, const model::Parameters<S>&, Data<S>&, VecIn<S>, VecIn<S>);      \
  PREFIX Vec3<S> centerOfMass<S>(const model::Model&, const model::Parameters<S>&, const Data<S>&);                \
  PREFIX S kineticEnergy<S>(const model::Model&, const model::Parameters<S>&, Data<S>&, VecIn<S>, VecIn<S>);       \
  PREFIX S potentialEnergy<S>(const model::Model&, const model::Parameters<S>&, const Data<S>&, const Vec3<double>&);

namespace rea::dynamics {
using Jet8 = ceres::Jet<double, 8>;
using Jet32 = ceres::Jet<double, 32>;
REA_DYNAMICS_INSTANTIATE(extern template, double)
REA_DYNAMICS_INSTANTIATE(extern template, Jet8)
REA_DYNAMICS_INSTANTIATE(extern template, Jet32)
}  // namespace rea::dynamics
