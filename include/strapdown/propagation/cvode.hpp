#pragma once
/// @file propagation/cvode.hpp
/// The same propagation as propagate.hpp (nominal plus every source, one
/// state) with SUNDIALS CVODE: Adams-Moulton with a fixed-point nonlinear
/// solver (the problem is not stiff, so no linear solver is needed),
/// stopping exactly at every event and restarting there, since the
/// right-hand side jumps at burn and rate changes. Needs SUNDIALS >= 6
/// (Debian 12: libsundials-dev 6.4.1); link SUNDIALS::cvode and
/// SUNDIALS::nvecserial.

#include "strapdown/propagation/propagator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace strapdown {

/// CVODE (Adams, fixed point) with scalar tolerances. Every component of
/// the state shares them: rtol governs the large nominal components, atol
/// the error states, which start at zero.
struct CvodePropagator {
  double rtol = 1e-10;
  double atol = 1e-12;
  long max_steps_per_interval = 5'000'000;
  /// The RK4 step of the random terms' covariance (covariance.hpp), which
  /// budget() computes beside this propagation.
  double covariance_step_s = default_step_s;

  double random_step_s() const { return covariance_step_s; }
  /// Not RK4: a budget's random terms get an RK4 pass of their own.
  std::optional<double> rk4_step_s() const { return std::nullopt; }

  template <typename Trajectory>
  Propagation<double> operator()(const Trajectory& mission, const std::vector<Sourced>& sources) const {
    struct Context {
      SUNContext ctx = nullptr;
      ~Context() { if (ctx) SUNContext_Free(&ctx); }
    } context;
    if (SUNContext_Create(nullptr, &context.ctx) != 0) throw NumericalError("CVODE: cannot create a SUNDIALS context");

    ErrorMatrixSystem<Trajectory> sys(mission, sources);
    const sunindextype n = sunindextype(layout::size(sys.lanes()));
    std::unique_ptr<_generic_N_Vector, void (*)(N_Vector)> y(N_VNew_Serial(n, context.ctx), N_VDestroy);
    if (!y) throw NumericalError("CVODE: cannot allocate the state vector");
    double* y_data = N_VGetArrayPointer(y.get());
    const Eigen::VectorXd x0 = initial_packed(mission, sources, sys.lanes());
    std::copy(x0.data(), x0.data() + n, y_data);

    const auto free_mem = [](void* m) { CVodeFree(&m); };
    std::unique_ptr<void, decltype(free_mem)> mem(CVodeCreate(CV_ADAMS, context.ctx), free_mem);
    std::unique_ptr<_generic_SUNNonlinearSolver, int (*)(SUNNonlinearSolver)> nls(
        SUNNonlinSol_FixedPoint(y.get(), 0, context.ctx), SUNNonlinSolFree);
    if (!mem || !nls) throw NumericalError("CVODE: cannot create the integrator");

    const std::vector<Interval<double>> intervals = event_intervals(mission);
    check(CVodeInit(mem.get(), &rhs<Trajectory>, intervals.front().begin_s, y.get()), "CVodeInit");
    check(CVodeSStolerances(mem.get(), rtol, atol), "CVodeSStolerances");
    check(CVodeSetUserData(mem.get(), &sys), "CVodeSetUserData");
    check(CVodeSetNonlinearSolver(mem.get(), nls.get()), "CVodeSetNonlinearSolver");
    check(CVodeSetMaxNumSteps(mem.get(), max_steps_per_interval), "CVodeSetMaxNumSteps");

    std::int64_t steps_taken = 0;
    for (std::size_t i = 0; i < intervals.size(); ++i) {
      const Interval<double>& iv = intervals[i];
      {
        Eigen::Map<Eigen::VectorXd> x(y_data, n);
        enter_interval(intervals, i, sys, x);  // an impulsive burn's jump, at an event
      }
      // Restart at every event: the right-hand side is discontinuous there.
      if (i > 0) check(CVodeReInit(mem.get(), iv.begin_s, y.get()), "CVodeReInit");
      check(CVodeSetStopTime(mem.get(), iv.end_s), "CVodeSetStopTime");
      double t = iv.begin_s;
      const int flag = CVode(mem.get(), iv.end_s, y.get(), &t, CV_NORMAL);
      if (flag < 0) {
        std::ostringstream msg;
        msg << "CVODE failed at t = " << t << " s: " << CVodeGetReturnFlagName(flag);
        throw NumericalError(msg.str());
      }
      long steps = 0;
      CVodeGetNumSteps(mem.get(), &steps);  // counters restart with CVodeReInit
      steps_taken += steps;
      check_flight(static_cast<const double*>(y_data), iv.end_s, surface_radius(mission));
    }
    // A given trajectory's nominal is its own at injection; the nominal
    // block CVODE carried is only the integral of its derivative.
    if constexpr (gives_state_v<Trajectory>) {
      layout::store(mission.state(mission.segment(intervals.back()), intervals.back().end_s).nav, y_data);
    }
    check_finite(Eigen::Map<const Eigen::VectorXd>(y_data, n));
    return propagation_from(static_cast<const double*>(y_data), sys.lanes(), sources.size(), intervals.back().end_s,
                            steps_taken, "cvode");
  }

 private:
  template <typename Trajectory>
  static int rhs(realtype t, N_Vector y, N_Vector ydot, void* user) {
    auto& sys = *static_cast<ErrorMatrixSystem<Trajectory>*>(user);
    const sunindextype n = N_VGetLength_Serial(y);
    const Eigen::Map<const Eigen::VectorXd> x(N_VGetArrayPointer(y), n);
    Eigen::Map<Eigen::VectorXd> dx(N_VGetArrayPointer(ydot), n);
    sys(x, dx, t);
    return 0;
  }

  static void check(int flag, const char* what) {
    if (flag != CV_SUCCESS)
      throw NumericalError(std::string("CVODE: ") + what + " failed: " + CVodeGetReturnFlagName(flag));
  }
};

}  // namespace strapdown
