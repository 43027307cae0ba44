#include "models/sundials/cvode_integrator.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <exception>
#include <string>
#include <type_traits>
#include <vector>

#include "models/errors.hpp"

namespace creepdem::models {

namespace {

void check(int flag, const char* what) {
  if (flag < 0)
    throw SolverError(std::string("CVODE: ") + what + " failed with flag " + std::to_string(flag) +
                      " (" + CVodeGetReturnFlagName(flag) + ")");
}

template <class T>
T* check_ptr(T* p, const char* what) {
  if (p == nullptr) throw SolverError(std::string("SUNDIALS: ") + what + " returned NULL");
  return p;
}

struct ContextDeleter {
  void operator()(SUNContext c) const { SUNContext_Free(&c); }
};
struct VectorDeleter {
  void operator()(N_Vector v) const { N_VDestroy(v); }
};
struct MatrixDeleter {
  void operator()(SUNMatrix m) const { SUNMatDestroy(m); }
};
struct SolverDeleter {
  void operator()(SUNLinearSolver s) const { SUNLinSolFree(s); }
};
struct CvodeDeleter {
  void operator()(void* mem) const { CVodeFree(&mem); }
};

}  // namespace

struct CvodeIntegrator::Impl {
  OdeSystem* system = nullptr;
  std::size_t n = 0;
  // Declaration order = reverse destruction order: CVODE memory goes first, context last.
  std::unique_ptr<std::remove_pointer_t<SUNContext>, ContextDeleter> ctx;
  std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter> y;
  std::unique_ptr<std::remove_pointer_t<N_Vector>, VectorDeleter> abstol;
  std::unique_ptr<std::remove_pointer_t<SUNMatrix>, MatrixDeleter> a;
  std::unique_ptr<std::remove_pointer_t<SUNLinearSolver>, SolverDeleter> ls;
  std::unique_ptr<void, CvodeDeleter> mem;
  // A C++ exception must not unwind through SUNDIALS' C frames: callbacks store it and return
  // an unrecoverable error; advance() rethrows it.
  std::exception_ptr pending;

  static int rhs_cb(realtype t, N_Vector yv, N_Vector ydot, void* user) {
    auto* self = static_cast<Impl*>(user);
    try {
      self->system->rhs(t, {N_VGetArrayPointer(yv), self->n}, {N_VGetArrayPointer(ydot), self->n});
      for (std::size_t i = 0; i < self->n; ++i)
        if (!std::isfinite(N_VGetArrayPointer(ydot)[i])) return 1;  // recoverable: smaller step
      return 0;
    } catch (...) {
      self->pending = std::current_exception();
      return -1;
    }
  }
  static int root_cb(realtype t, N_Vector yv, realtype* g, void* user) {
    auto* self = static_cast<Impl*>(user);
    try {
      self->system->roots(t, {N_VGetArrayPointer(yv), self->n}, {g, self->system->num_roots()});
      return 0;
    } catch (...) {
      self->pending = std::current_exception();
      return -1;
    }
  }
};

CvodeIntegrator::CvodeIntegrator(OdeSystem& system, const CvodeSettings& settings)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.system = &system;
  m.n = system.size();
  if (m.n == 0) throw InputError("CvodeIntegrator: empty system");
  SUNContext ctx = nullptr;
  check(SUNContext_Create(nullptr, &ctx), "SUNContext_Create");
  m.ctx.reset(ctx);
  const auto len = static_cast<sunindextype>(m.n);
  m.y.reset(check_ptr(N_VNew_Serial(len, ctx), "N_VNew_Serial"));
  m.abstol.reset(check_ptr(N_VNew_Serial(len, ctx), "N_VNew_Serial"));
  N_VConst(0.0, m.y.get());
  if (!settings.absolute_tolerance.empty() && settings.absolute_tolerance.size() != m.n)
    throw InputError("CvodeSettings: absolute_tolerance has " +
                     std::to_string(settings.absolute_tolerance.size()) + " entries for " +
                     std::to_string(m.n) + " states");
  for (std::size_t i = 0; i < m.n; ++i)
    N_VGetArrayPointer(m.abstol.get())[i] =
        settings.absolute_tolerance.empty() ? 1e-14 : settings.absolute_tolerance[i];
  m.a.reset(check_ptr(SUNDenseMatrix(len, len, ctx), "SUNDenseMatrix"));
  m.ls.reset(check_ptr(SUNLinSol_Dense(m.y.get(), m.a.get(), ctx), "SUNLinSol_Dense"));
  m.mem.reset(check_ptr(CVodeCreate(CV_BDF, ctx), "CVodeCreate"));
  void* mem = m.mem.get();
  check(CVodeInit(mem, &Impl::rhs_cb, 0.0, m.y.get()), "CVodeInit");
  check(CVodeSetUserData(mem, &m), "CVodeSetUserData");
  check(CVodeSVtolerances(mem, settings.relative_tolerance, m.abstol.get()), "CVodeSVtolerances");
  check(CVodeSetLinearSolver(mem, m.ls.get(), m.a.get()), "CVodeSetLinearSolver");
  check(CVodeSetMaxNumSteps(mem, settings.max_steps), "CVodeSetMaxNumSteps");
  if (settings.max_step > 0.0) check(CVodeSetMaxStep(mem, settings.max_step), "CVodeSetMaxStep");
  if (system.num_roots() > 0) {
    check(CVodeRootInit(mem, static_cast<int>(system.num_roots()), &Impl::root_cb),
          "CVodeRootInit");
    // Events are thresholds crossed from below (damage growing, rate accelerating); a rate that
    // starts above its cap and decays (primary creep) is not a failure.
    std::vector<int> direction(system.num_roots(), 1);
    check(CVodeSetRootDirection(mem, direction.data()), "CVodeSetRootDirection");
  }
  // Library warnings go to our exceptions, not to stderr.
  check(CVodeSetErrFile(mem, nullptr), "CVodeSetErrFile");
}

CvodeIntegrator::~CvodeIntegrator() = default;

void CvodeIntegrator::reinit(double t0, std::span<const double> y0) {
  Impl& m = *impl_;
  if (y0.size() != m.n) throw InputError("CvodeIntegrator::reinit: wrong state size");
  for (std::size_t i = 0; i < m.n; ++i) N_VGetArrayPointer(m.y.get())[i] = y0[i];
  check(CVodeReInit(m.mem.get(), t0, m.y.get()), "CVodeReInit");
}

AdvanceResult CvodeIntegrator::advance(double tout, double tstop) {
  Impl& m = *impl_;
  void* mem = m.mem.get();
  check(CVodeSetStopTime(mem, tstop), "CVodeSetStopTime");
  realtype t = 0.0;
  const int flag = CVode(mem, tout, m.y.get(), &t, CV_NORMAL);
  if (m.pending) {
    auto e = m.pending;
    m.pending = nullptr;
    std::rethrow_exception(e);
  }
  check(flag, "CVode");
  AdvanceResult r;
  r.time = t;
  if (flag == CV_ROOT_RETURN) {
    r.status = AdvanceStatus::root;
    r.roots_found.assign(m.system->num_roots(), 0);
    check(CVodeGetRootInfo(mem, r.roots_found.data()), "CVodeGetRootInfo");
  }
  return r;
}

std::span<const double> CvodeIntegrator::state() const {
  return {N_VGetArrayPointer(impl_->y.get()), impl_->n};
}

long CvodeIntegrator::steps_taken() const {
  long n = 0;
  check(CVodeGetNumSteps(impl_->mem.get(), &n), "CVodeGetNumSteps");
  return n;
}

}  // namespace creepdem::models
