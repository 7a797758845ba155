#include "axo/models/hill_muscle.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace axo::models {

HillConstants hill_constants(const HillParameters& p) noexcept {
  HillConstants c{};
  c.L_CE0 = p.L_CE0_mm;
  c.phi_m = p.phi_m;
  c.inv_phi_v = 1.0 / p.phi_v;
  c.F_CEmax = p.F_CEmax_N;
  c.fast_factor = 0.5 * (2.0 * p.L_CE0_mm + 8.0 * p.L_CE0_mm * p.xi);
  const double F_SEmax = 1.3 * p.F_CEmax_N, dL_SEmax = 0.03 * p.L_ts_mm;
  c.se_gain = F_SEmax / std::expm1(p.S_SE);
  c.se_rate = p.S_SE / dL_SEmax;
  const double F_PEmax = 0.05 * p.F_CEmax_N, dL_PEmax = p.L_max_mm - (p.L_CE0_mm + p.L_ts_mm);
  c.pe_gain = F_PEmax / std::expm1(p.S_PE);
  c.pe_rate = p.S_PE / dL_PEmax;
  c.bracket = 1.0001 * std::log1p(p.F_CEmax_N * (0.1433 / 0.1074) / c.se_gain) / c.se_rate + 1e-9;
  return c;
}

HillSolution hill_equilibrium(const HillConstants& c, double a, double dl, double prev,
                              double inv_Ts, double warm) noexcept {
  const HillSampleTerms<double> terms = hill_sample_terms(c, a, inv_Ts);
  double lo = dl - c.bracket, hi = dl;
  double x = std::clamp(warm, lo, hi), F_CE = 0.0;
  for (int it = 0; it < kHillMaxIterations; ++it) {
    double r, dr;
    hill_residual(c, terms, dl, prev, x, r, dr, F_CE, ScalarMath::exp);
    if (r > 0)
      lo = x;
    else
      hi = x;
    const double step = r / dr;
    if (dr < 0 && std::abs(step) <= kHillStepTolerance) {  // converged: the last Newton step
      x -= step;
      break;
    }
    double next = x - step;
    if (!(dr < 0) || !(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const bool done = std::abs(next - x) <= kHillStepTolerance;
    x = next;
    if (done) break;
  }
  return {x, F_CE};
}

HillMuscle::HillMuscle(const HillParameters& p, double Ts) : p_(p), Ts_(Ts) {
  const bool ok = p.L_CE0_mm > 0 && p.L_ts_mm > 0 && p.F_CEmax_N > 0 && p.phi_v > 0 && p.S_PE > 0 &&
                  p.S_SE > 0 && p.L_max_mm > p.L_CE0_mm + p.L_ts_mm && Ts > 0 &&
                  std::isfinite(p.xi) && std::isfinite(p.phi_m);
  if (!ok)
    throw std::invalid_argument(
        "HillMuscle: need positive L_CE0, L_ts, F_CEmax, phi_v, S_PE, S_SE, sample period, and "
        "L_max > L_CE0 + L_ts");
  c_ = hill_constants(p);
}

HillSample HillMuscle::step(double a, double dl_PE) noexcept {
  a = std::clamp(a, 0.0, 1.0);
  const double inv_Ts = first_ ? 0.0 : 1.0 / Ts_;
  double x = dl_PE;  // no activation: the tendon is slack, F_CE = 0
  HillSample out;
  if (a > 0) {
    const double warm = first_ ? dl_PE - 0.5 * c_.bracket : dl_PE - (prev_dl_PE_ - prev_dl_CE_);
    const HillSolution sol = hill_equilibrium(c_, a, dl_PE, prev_dl_CE_, inv_Ts, warm);
    x = sol.x;
    out.F_CE_N = sol.F_CE;
  }
  out.dl_CE_mm = x;
  out.F_PE_N = c_.pe_gain * (ScalarMath::exp(c_.pe_rate * dl_PE) - 1.0);
  out.F_N = out.F_PE_N + out.F_CE_N;
  prev_dl_CE_ = x;
  prev_dl_PE_ = dl_PE;
  first_ = false;
  return out;
}

}  // namespace axo::models
