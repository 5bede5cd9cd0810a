// The closed loop integrated by CVODES (SUNDIALS 6): Adams–Moulton with fixed-point iteration,
// since the loop is not stiff (its poles sit near −√kp). The state is x = (q, q̇) in reduced
// coordinates; every frame time is a stop time, so frames are step ends, not interpolants.
#include <cstdlib>
#include <exception>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "rea/elim/rollout.hpp"
#include "rhs.hpp"

static_assert(SUNDIALS_VERSION_MAJOR >= 6, "the SUNContext API needs SUNDIALS 6 or later");

namespace rea::elim {

namespace {

constexpr long kMaxSteps = 100000;  // per frame interval; the loop needs a few dozen

struct ContextFree {
  void operator()(SUNContext c) const { SUNContext_Free(&c); }
};
struct VectorFree {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct SolverFree {
  void operator()(SUNNonlinearSolver s) const { SUNNonlinSolFree(s); }
};
struct MemoryFree {
  void operator()(void* m) const { CVodeFree(&m); }
};

/// CVodeGetReturnFlagName's string is malloc'd and the caller's to free.
std::string flagName(int flag) {
  std::unique_ptr<char, decltype(&std::free)> name(CVodeGetReturnFlagName(flag), &std::free);
  return name ? std::string(name.get()) : std::to_string(flag);
}

/// What the C callbacks reach through their user data. Exceptions must not cross CVODES, so
/// the right-hand side parks one here and CVode's caller rethrows it.
struct Callbacks {
  detail::Rhs& f;
  Eigen::VectorXd q, v;
  std::exception_ptr error;
  std::string message;  ///< CVODES's last error message
};

int rhsCallback(sunrealtype t, N_Vector y, N_Vector ydot, void* data) noexcept {
  Callbacks& c = *static_cast<Callbacks*>(data);
  const int n = int(c.q.size());
  try {
    const double* x = N_VGetArrayPointer(y);
    c.q = Eigen::Map<const Eigen::VectorXd>(x, n);
    c.v = Eigen::Map<const Eigen::VectorXd>(x + n, n);
    const Eigen::VectorXd& qdd = c.f(t, c.q, c.v);
    double* dx = N_VGetArrayPointer(ydot);
    Eigen::Map<Eigen::VectorXd>(dx, n) = c.v;
    Eigen::Map<Eigen::VectorXd>(dx + n, n) = qdd;
    return 0;
  } catch (...) {
    c.error = std::current_exception();
    return -1;  // unrecoverable: CVode stops at once
  }
}

/// Keeps the message for the exception instead of printing it to stderr.
void errorCallback(int, const char*, const char* function, char* msg, void* data) noexcept {
  try {
    static_cast<Callbacks*>(data)->message = std::string(function) + ": " + msg;
  } catch (...) {}
}

void check(int flag, const char* call) {
  if (flag < 0) throw std::runtime_error(std::string("CVODES setup: ") + call + " failed (" + flagName(flag) + ")");
}

/// One CVODES integrator from (q0, v0) at t = 0; members are freed in reverse order.
class Cvodes {
 public:
  Cvodes(const DesignPoint& point, const IntegratorOptions& options, Callbacks& callbacks) {
    const int n = int(point.q0.size());
    SUNContext ctx = nullptr;
    check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
    ctx_.reset(ctx);
    y_.reset(N_VNew_Serial(2 * n, ctx));
    if (!y_) throw std::runtime_error("CVODES setup: N_VNew_Serial failed");
    Eigen::Map<Eigen::VectorXd> x(N_VGetArrayPointer(y_.get()), 2 * n);
    x << point.q0, point.v0;
    mem_.reset(CVodeCreate(CV_ADAMS, ctx));
    if (!mem_) throw std::runtime_error("CVODES setup: CVodeCreate failed");
    void* mem = mem_.get();
    check(CVodeSetErrHandlerFn(mem, errorCallback, &callbacks), "CVodeSetErrHandlerFn");
    check(CVodeInit(mem, rhsCallback, 0.0, y_.get()), "CVodeInit");
    check(CVodeSetUserData(mem, &callbacks), "CVodeSetUserData");
    check(CVodeSStolerances(mem, options.rtol, options.atol), "CVodeSStolerances");
    check(CVodeSetMaxNumSteps(mem, kMaxSteps), "CVodeSetMaxNumSteps");
    nls_.reset(SUNNonlinSol_FixedPoint(y_.get(), 0, ctx));
    if (!nls_) throw std::runtime_error("CVODES setup: SUNNonlinSol_FixedPoint failed");
    check(CVodeSetNonlinearSolver(mem, nls_.get()), "CVodeSetNonlinearSolver");
  }

  /// Integrates to exactly `tout`; returns CVODES's flag and the time reached in `t`.
  int advance(double tout, double* t) {
    check(CVodeSetStopTime(mem_.get(), tout), "CVodeSetStopTime");
    return CVode(mem_.get(), tout, y_.get(), t, CV_NORMAL);
  }
  const double* state() const { return N_VGetArrayPointer(y_.get()); }

 private:
  std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextFree> ctx_;
  std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorFree> y_;
  std::unique_ptr<std::remove_pointer_t<SUNNonlinearSolver>, SolverFree> nls_;
  std::unique_ptr<void, MemoryFree> mem_;  // CVodeFree first: it still points at nls_
};

void checkInputs(const ClosedLoopModel& cl, const DesignPoint& point, const Eigen::VectorXd& frame_times) {
  if (point.q0.size() != cl.n() || point.v0.size() != cl.n())
    throw std::invalid_argument("rolloutCvodes: the initial state does not match the model");
  if (frame_times.size() == 0 || frame_times[0] != 0.0)
    throw std::invalid_argument("rolloutCvodes: the frame times must start at 0");
  for (int i = 1; i < int(frame_times.size()); ++i)
    if (!(frame_times[i] > frame_times[i - 1]))
      throw std::invalid_argument("rolloutCvodes: the frame times must increase");
}

DivergenceError solverFailure(const ClosedLoopModel& cl, double t, int flag, const Callbacks& callbacks,
                              const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  double worst_v = 0.0;
  const std::string dof = detail::reducedName(cl, detail::worstCoordinate(q, v, &worst_v));
  std::ostringstream m;
  m.precision(6);
  m << "the closed loop diverged: CVODES stopped at t = " << t << " s of the window with " << flagName(flag) << " ("
    << callbacks.message << "); worst coordinate " << dof;
  return DivergenceError(m.str(), t, dof);
}

}  // namespace

Rollout rolloutCvodes(const ClosedLoopModel& cl, const DesignPoint& point, const Eigen::VectorXd& frame_times,
                      const IntegratorOptions& options) {
  checkInputs(cl, point, frame_times);
  const int n = cl.n(), frames = int(frame_times.size());
  detail::checkState(cl, 0.0, point.q0, point.v0);  // before CVODES sees a NaN
  detail::Rhs f(cl, point);
  Callbacks callbacks{f, Eigen::VectorXd(n), Eigen::VectorXd(n), nullptr, {}};
  Cvodes solver(point, options, callbacks);
  Rollout r;
  r.times = frame_times;
  r.q.resize(frames, n);
  r.v.resize(frames, n);
  Eigen::VectorXd q = point.q0, v = point.v0;
  for (int fr = 0; fr < frames; ++fr) {
    double t = 0.0;
    if (fr > 0) {
      const int flag = solver.advance(frame_times[fr], &t);
      if (callbacks.error) std::rethrow_exception(callbacks.error);
      q = Eigen::Map<const Eigen::VectorXd>(solver.state(), n);
      v = Eigen::Map<const Eigen::VectorXd>(solver.state() + n, n);
      if (flag < 0) throw solverFailure(cl, t, flag, callbacks, q, v);
      detail::checkState(cl, t, q, v);
    }
    f(frame_times[fr], q, v);  // the residual at the frame itself, not only at CVODES's points
    r.q.row(fr) = q.transpose();
    r.v.row(fr) = v.transpose();
  }
  r.max_residual_force = f.max_force;
  r.max_residual_moment = f.max_moment;
  r.stages = f.evaluations;
  return r;
}

}  // namespace rea::elim
