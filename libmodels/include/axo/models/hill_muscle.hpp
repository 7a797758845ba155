// The Hill-type muscle of the thesis (MODEL.md section 5, thesis 9.2-9.4): a contractile element
// CE in parallel with a passive element PE, in series with a tendon SE. Lengths in mm, forces in N.
//
//   F_PE = F_PEmax / (e^S_PE - 1) (e^(S_PE dl_PE / dL_PEmax) - 1),  F_PEmax = 0.05 F_CEmax,
//          dL_PEmax = L_max - (L_CE0 + L_ts)
//   F_SE = F_SEmax / (e^S_SE - 1) (e^(S_SE dl_SE / dL_SEmax) - 1),  F_SEmax = 1.3 F_CEmax,
//          dL_SEmax = 0.03 L_ts,  dl_SE = dl_PE - dl_CE
//   F_CE = a f(dl_CE) g(v_CE) F_CEmax,  f = exp(-((dl_CE / L_CE0 - phi_m) / phi_v)^2 / 2),
//   g(v) = 0.1433 / (0.1074 + exp(-1.3 sinh(2.8 v / V_CE0 + 1.64))),
//   V_CE0 = (a + 1) (2 L_CE0 + 8 L_CE0 xi) / 2 [mm/s],  v_CE[n] = (dl_CE[n] - dl_CE[n-1]) / T_s
//
// Each sample solves r(x) = F_SE(dl_PE - x) - F_CE(x) = 0 for x = dl_CE[n] on a bracket that
// always holds a root: at x = dl_PE the tendon is at rest (F_SE = 0 <= F_CE), and at
// x = dl_PE - s the tendon force exceeds the largest possible F_CE (a F_CEmax 0.1433/0.1074).
// The solver is a safeguarded Newton iteration (hill_equilibrium below): warm-started from the
// previous sample's tendon stretch, each residual shrinks the bracket, and a Newton step that
// leaves it (or a non-negative slope) is replaced by bisection, so it cannot diverge; it stops
// when a step is below 1e-12 (1 + |x|) mm, at most 200 iterations. Every exponent is clamped to
// [-700, 700], so no parameter inside the bounds and no finite angle yields NaN or inf.
//
// The equations and the iteration are written once, templated on the arithmetic (`Math`), so the
// calibration's batched kernel (libident muscle_objective) runs the very same steps on several
// candidate parameter sets at once; only the exponential's implementation differs.
// Muscle force F = F_PE + F_CE (MODEL.md section 5).
#pragma once

#include <algorithm>
#include <cmath>

#include "axo/models/muscle_geometry.hpp"

namespace axo::models {

/// The 13 parameters of one muscle (thesis Table 10.1, MODEL.md names).
struct HillParameters {
  double C1{}, C2{}, A{}, d_s{};  ///< excitation/activation (d in seconds)
  double L_max_mm{}, L_CE0_mm{}, L_ts_mm{};
  double F_CEmax_N{};
  double xi{};  ///< fraction of fast fibres
  double S_PE{}, S_SE{};
  double phi_m{}, phi_v{};
};

struct HillSample {
  double dl_CE_mm{}, F_PE_N{}, F_CE_N{}, F_N{};
};

inline constexpr double kHillStepTolerance = 1e-12;  ///< relative to 1 + |x| [mm]
inline constexpr int kHillMaxIterations = 200;

/// The quantities of one muscle that the per-sample solve needs, derived once from the parameters.
struct HillConstants {
  double L_CE0, phi_m, inv_phi_v, F_CEmax;
  double fast_factor;       ///< V_CE0 / (a + 1) = (2 L_CE0 + 8 L_CE0 xi) / 2 [mm/s]
  double se_gain, se_rate;  ///< F_SE(u) = se_gain (e^(se_rate u) - 1)
  double pe_gain, pe_rate;  ///< F_PE(dl) = pe_gain (e^(pe_rate dl) - 1)
};

/// The bracket's width below dl_PE for activation a: F_SE(s) = a F_CEmax 0.1433 / 0.1074 (the
/// largest F_CE), widened by 0.01 % + 1e-9 mm.
inline double hill_bracket_width(const HillConstants& c, double a) noexcept {
  const double bound = a * c.F_CEmax * (0.1433 / 0.1074);
  return 1.0001 * std::log1p(bound / c.se_gain) / c.se_rate + 1e-9;
}
HillConstants hill_constants(const HillParameters& p) noexcept;

/// Scalar arithmetic for hill_equilibrium (std::exp; the reference).
struct ScalarMath {
  using T = double;
  static double exp(double x) noexcept { return std::exp(std::clamp(x, -700.0, 700.0)); }
};

/// r(x) and dr/dx at x for activation a (> 0), length change dl, previous dl_CE, and
/// inv_Ts = 1/T_s (0 on the first sample: no velocity). Also returns F_CE(x) in `F_CE`.
template <class T, class Exp>
inline void hill_residual(const HillConstants& c, T a, T dl, T prev, double inv_Ts, T x, T& r,
                          T& dr, T& F_CE, Exp exp) noexcept {
  const T z = (x / c.L_CE0 - c.phi_m) * c.inv_phi_v;
  const T f = exp(-0.5 * z * z);
  const T df = -f * z * (c.inv_phi_v / c.L_CE0);
  const T inv_V0 = 1.0 / ((a + 1.0) * c.fast_factor);
  const T y = 2.8 * (x - prev) * inv_Ts * inv_V0 + 1.64;
  const T ey = exp(y), emy = 1.0 / ey;
  const T sh = 0.5 * (ey - emy), ch = 0.5 * (ey + emy);
  const T E = exp(-1.3 * sh);
  const T den = 1.0 / (0.1074 + E);
  const T g = 0.1433 * den;
  const T dg = g * den * E * 1.3 * ch * 2.8 * inv_V0 * inv_Ts;
  const T aF = a * c.F_CEmax;
  F_CE = aF * f * g;
  const T es = exp(c.se_rate * (dl - x));
  r = c.se_gain * (es - 1.0) - F_CE;
  dr = -c.se_gain * c.se_rate * es - aF * (df * g + f * dg);
}

/// The safeguarded Newton solve of one sample (scalar). a in (0, 1]; warm is the starting guess
/// (clamped into the bracket [dl - hill_bracket_width, dl]).
double hill_equilibrium(const HillConstants& c, double a, double dl, double prev, double inv_Ts,
                        double warm) noexcept;

class HillMuscle {
 public:
  /// Throws std::invalid_argument for parameters that make the model undefined (non-positive
  /// lengths or forces, L_max <= L_CE0 + L_ts, phi_v <= 0, S <= 0).
  HillMuscle(const HillParameters& p, double sample_period_s = 0.01);
  /// One sample: activation a in [0, 1] and the unit's length change dl_PE [mm].
  HillSample step(double activation, double dl_PE_mm) noexcept;
  void reset() noexcept { first_ = true; }

 private:
  HillParameters p_;
  double Ts_;
  HillConstants c_;
  double prev_dl_CE_{0.0}, prev_dl_PE_{0.0};
  bool first_{true};
};

}  // namespace axo::models
