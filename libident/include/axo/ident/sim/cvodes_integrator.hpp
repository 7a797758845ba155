// A small RAII wrapper around SUNDIALS CVODES (6.4) for the low-dimensional ODEs of the arm.
//
// One object integrates one system y' = f(t, y) of fixed size. `reset` starts (or restarts, after a
// discontinuity in the input) at (t0, y0); `advance` integrates up to t_out without stepping past
// it (CVodeSetStopTime), so piecewise inputs can be applied interval by interval.
//
// Methods: Adams-Moulton with fixed-point iteration (default: the arm's ODEs are not stiff), or BDF
// with Newton iteration and a dense direct solver (for stiff plants such as end-stop contacts).
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <string>

namespace axo::ident {

enum class IntegratorKind { cvodes, forward_euler };
enum class CvodesMethod { adams, bdf };

const char* to_string(IntegratorKind k);
/// "cvodes" or "euler"; throws std::invalid_argument otherwise.
IntegratorKind parse_integrator_kind(const std::string& text);

struct IntegratorOptions {
  IntegratorKind kind{IntegratorKind::cvodes};
  CvodesMethod method{CvodesMethod::adams};
  double relative_tolerance{1e-9};
  double absolute_tolerance{1e-10};
  long max_steps_per_interval{100000};
};

/// f(t, y, ydot): writes y' into ydot; y and ydot have the system's size.
using OdeRhs = std::function<void(double t, const double* y, double* ydot)>;

class CvodesIntegrator {
 public:
  CvodesIntegrator(std::size_t size, OdeRhs rhs, const IntegratorOptions& options = {});
  ~CvodesIntegrator();
  CvodesIntegrator(const CvodesIntegrator&) = delete;
  CvodesIntegrator& operator=(const CvodesIntegrator&) = delete;

  /// (Re)starts the integration at (t0, y0).
  void reset(double t0, const double* y0);
  /// Integrates from the current time to t_out (> current time) and writes y(t_out).
  /// Throws std::runtime_error with CVODES's message when the solver fails.
  void advance(double t_out, double* y);

  std::size_t size() const { return size_; }
  /// Total internal steps taken since construction.
  long steps() const;

 private:
  struct Impl;
  std::size_t size_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace axo::ident
