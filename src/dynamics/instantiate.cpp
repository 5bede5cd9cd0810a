#include "rea/dynamics/algorithms.hpp"

namespace rea::dynamics {
REA_DYNAMICS_INSTANTIATE(template, double)
REA_DYNAMICS_INSTANTIATE(template, Jet8)
REA_DYNAMICS_INSTANTIATE(template, Jet32)
}  // namespace rea::dynamics
