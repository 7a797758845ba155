#include "axo/models/hill_muscle.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace axo::models {

namespace {

double bounded_exp(double x) noexcept { return std::exp(std::clamp(x, -700.0, 700.0)); }
double bounded_expm1(double x) noexcept { return std::expm1(std::clamp(x, -700.0, 700.0)); }

/// F_max / (e^S - 1) (e^(S x / L) - 1)
double exponential_spring(double F_max, double S, double x, double L) noexcept {
  return F_max / std::expm1(S) * bounded_expm1(S * x / L);
}

}  // namespace

HillMuscle::HillMuscle(const HillParameters& p, double Ts) : p_(p), Ts_(Ts) {
  const bool ok = p.L_CE0_mm > 0 && p.L_ts_mm > 0 && p.F_CEmax_N > 0 && p.phi_v > 0 && p.S_PE > 0 &&
                  p.S_SE > 0 && p.L_max_mm > p.L_CE0_mm + p.L_ts_mm && Ts > 0 &&
                  std::isfinite(p.xi) && std::isfinite(p.phi_m);
  if (!ok)
    throw std::invalid_argument(
        "HillMuscle: need positive L_CE0, L_ts, F_CEmax, phi_v, S_PE, S_SE, sample period, and "
        "L_max > L_CE0 + L_ts");
  F_PEmax_ = 0.05 * p.F_CEmax_N;
  dL_PEmax_ = p.L_max_mm - (p.L_CE0_mm + p.L_ts_mm);
  F_SEmax_ = 1.3 * p.F_CEmax_N;
  dL_SEmax_ = 0.03 * p.L_ts_mm;
}

HillSample HillMuscle::step(double a, double dl_PE) noexcept {
  a = std::clamp(a, 0.0, 1.0);
  const double V_CE0 = 0.5 * (a + 1.0) * (2.0 * p_.L_CE0_mm + 8.0 * p_.L_CE0_mm * p_.xi);
  const bool first = first_;
  const double prev = prev_dl_CE_;
  auto F_CE = [&](double x) {
    const double z = (x / p_.L_CE0_mm - p_.phi_m) / p_.phi_v;
    const double f = bounded_exp(-0.5 * z * z);
    const double v = first ? 0.0 : (x - prev) / Ts_;
    const double s = std::sinh(std::clamp(2.8 * v / V_CE0 + 1.64, -700.0, 700.0));
    const double g = 0.1433 / (0.1074 + bounded_exp(-1.3 * s));
    return a * f * g * p_.F_CEmax_N;
  };
  auto residual = [&](double x) {
    return exponential_spring(F_SEmax_, p_.S_SE, dl_PE - x, dL_SEmax_) - F_CE(x);
  };
  // Bracket: hi = dl_PE (F_SE = 0), lo = dl_PE - s with F_SE(s) >= the largest F_CE.
  const double bound = a * p_.F_CEmax_N * (0.1433 / 0.1074);
  double x;
  if (bound <= 0.0) {
    x = dl_PE;
  } else {
    const double s = dL_SEmax_ / p_.S_SE * std::log1p(bound * std::expm1(p_.S_SE) / F_SEmax_);
    double lo = dl_PE - 1.0001 * s - 1e-9, hi = dl_PE;
    for (int it = 0; it < 64 && hi - lo > 1e-9; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (residual(mid) > 0)
        lo = mid;
      else
        hi = mid;
    }
    x = 0.5 * (lo + hi);
  }
  HillSample out;
  out.dl_CE_mm = x;
  out.F_CE_N = F_CE(x);
  out.F_PE_N = exponential_spring(F_PEmax_, p_.S_PE, dl_PE, dL_PEmax_);
  out.F_N = out.F_PE_N + out.F_CE_N;
  prev_dl_CE_ = x;
  first_ = false;
  return out;
}

}  // namespace axo::models
