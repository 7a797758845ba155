#include "axo/ident/sim/cvodes_integrator.hpp"

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <stdexcept>

namespace axo::ident {

const char* to_string(IntegratorKind k) { return k == IntegratorKind::cvodes ? "cvodes" : "euler"; }

IntegratorKind parse_integrator_kind(const std::string& text) {
  if (text == "cvodes") return IntegratorKind::cvodes;
  if (text == "euler") return IntegratorKind::forward_euler;
  throw std::invalid_argument("integrator '" + text + "': expected cvodes or euler");
}

struct CvodesIntegrator::Impl {
  SUNContext ctx{nullptr};
  void* mem{nullptr};
  N_Vector y{nullptr};
  SUNMatrix A{nullptr};
  SUNLinearSolver LS{nullptr};
  SUNNonlinearSolver NLS{nullptr};
  OdeRhs rhs;
  IntegratorOptions options;
  bool initialised{false};

  static int f(realtype t, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<Impl*>(user);
    try {
      self->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
    } catch (...) {
      return -1;  // unrecoverable: CVODES stops and advance() reports it
    }
    return 0;
  }

  ~Impl() {
    if (mem) CVodeFree(&mem);
    if (NLS) SUNNonlinSolFree(NLS);
    if (LS) SUNLinSolFree(LS);
    if (A) SUNMatDestroy(A);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

namespace {
void check(int flag, const char* what) {
  if (flag < 0)
    throw std::runtime_error(std::string("CVODES ") + what +
                             " failed: " + CVodeGetReturnFlagName(flag));
}
}  // namespace

CvodesIntegrator::CvodesIntegrator(std::size_t size, OdeRhs rhs, const IntegratorOptions& options)
    : size_(size), impl_(std::make_unique<Impl>()) {
  if (size == 0) throw std::invalid_argument("CvodesIntegrator: size must be positive");
  if (!rhs) throw std::invalid_argument("CvodesIntegrator: rhs is empty");
  if (!(options.relative_tolerance > 0) || !(options.absolute_tolerance > 0))
    throw std::invalid_argument("CvodesIntegrator: tolerances must be positive");
  impl_->rhs = std::move(rhs);
  impl_->options = options;
  if (SUNContext_Create(nullptr, &impl_->ctx) != 0)
    throw std::runtime_error("SUNContext_Create failed");
  impl_->y = N_VNew_Serial(static_cast<sunindextype>(size), impl_->ctx);
  if (!impl_->y) throw std::runtime_error("N_VNew_Serial failed");
  N_VConst(0.0, impl_->y);
  impl_->mem = CVodeCreate(options.method == CvodesMethod::adams ? CV_ADAMS : CV_BDF, impl_->ctx);
  if (!impl_->mem) throw std::runtime_error("CVodeCreate failed");
}

CvodesIntegrator::~CvodesIntegrator() = default;

void CvodesIntegrator::reset(double t0, const double* y0) {
  double* data = N_VGetArrayPointer(impl_->y);
  for (std::size_t k = 0; k < size_; ++k) data[k] = y0[k];
  if (!impl_->initialised) {
    check(CVodeInit(impl_->mem, &Impl::f, t0, impl_->y), "CVodeInit");
    check(CVodeSetUserData(impl_->mem, impl_.get()), "CVodeSetUserData");
    check(CVodeSStolerances(impl_->mem, impl_->options.relative_tolerance,
                            impl_->options.absolute_tolerance),
          "CVodeSStolerances");
    check(CVodeSetMaxNumSteps(impl_->mem, impl_->options.max_steps_per_interval),
          "CVodeSetMaxNumSteps");
    if (impl_->options.method == CvodesMethod::adams) {
      impl_->NLS = SUNNonlinSol_FixedPoint(impl_->y, 0, impl_->ctx);
      if (!impl_->NLS) throw std::runtime_error("SUNNonlinSol_FixedPoint failed");
      check(CVodeSetNonlinearSolver(impl_->mem, impl_->NLS), "CVodeSetNonlinearSolver");
    } else {
      const auto n = static_cast<sunindextype>(size_);
      impl_->A = SUNDenseMatrix(n, n, impl_->ctx);
      impl_->LS = SUNLinSol_Dense(impl_->y, impl_->A, impl_->ctx);
      if (!impl_->A || !impl_->LS) throw std::runtime_error("dense linear solver setup failed");
      check(CVodeSetLinearSolver(impl_->mem, impl_->LS, impl_->A), "CVodeSetLinearSolver");
    }
    impl_->initialised = true;
  } else {
    check(CVodeReInit(impl_->mem, t0, impl_->y), "CVodeReInit");
  }
}

void CvodesIntegrator::advance(double t_out, double* y) {
  if (!impl_->initialised) throw std::logic_error("CvodesIntegrator::advance before reset");
  check(CVodeSetStopTime(impl_->mem, t_out), "CVodeSetStopTime");
  realtype t_reached = 0.0;
  const int flag = CVode(impl_->mem, t_out, impl_->y, &t_reached, CV_NORMAL);
  check(flag, "CVode");
  const double* data = N_VGetArrayPointer(impl_->y);
  for (std::size_t k = 0; k < size_; ++k) y[k] = data[k];
}

long CvodesIntegrator::steps() const {
  long n = 0;
  if (impl_->initialised) CVodeGetNumSteps(impl_->mem, &n);
  return n;
}

}  // namespace axo::ident
