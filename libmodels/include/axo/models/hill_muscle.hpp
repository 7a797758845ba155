// The Hill-type muscle of the thesis (`docs/reference/model.md#the-hill-muscle`, thesis 9.2-9.4): a
// contractile element CE in parallel with a passive element PE, in series with a tendon SE. Lengths
// in mm, forces in N.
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
// x = dl_PE - s the tendon force exceeds the largest possible F_CE (F_CEmax 0.1433/0.1074, at
// full activation, so one bracket serves every activation).
// The solver is a safeguarded Newton iteration (hill_equilibrium below): warm-started from the
// previous sample's tendon stretch, each residual shrinks the bracket, and a Newton step that
// leaves it (or a non-negative slope) is replaced by bisection, so it cannot diverge; it stops
// after a Newton step below 1e-8 mm (quadratic convergence leaves ~1e-15 mm), at most 200
// iterations. Every exponent is clamped to
// [-700, 700], so no parameter inside the bounds and no finite angle yields NaN or inf.
//
// The equations and the iteration are written once, templated on the arithmetic (`Math`), so the
// calibration's batched kernel (libident muscle_objective) runs the very same steps on several
// candidate parameter sets at once; only the exponential's implementation differs.
// Muscle force F = F_PE + F_CE (`docs/reference/model.md#the-hill-muscle`).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

#include "axo/models/muscle_geometry.hpp"

namespace axo::models {

/// The 13 parameters of one muscle (thesis Table 10.1); their names, units, bounds and order are
/// in hill_parameter_table.hpp.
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

/// Newton stops after a step below this [mm]: its error is then about (r''/2r') 1e-16 mm^2, far
/// below 1e-12 mm for the springs' stiffness inside the bounds. Bisection stops at this width.
inline constexpr double kHillStepTolerance = 1e-8;
inline constexpr int kHillMaxIterations = 200;

/// The quantities of one muscle that the per-sample solve needs, derived once from the parameters;
/// templated so a batch of candidates can hold one value per lane.
template <class T>
struct BasicHillConstants {
  T L_CE0, phi_m, inv_phi_v, F_CEmax;
  T fast_factor;       ///< V_CE0 / (a + 1) = (2 L_CE0 + 8 L_CE0 xi) / 2 [mm/s]
  T se_gain, se_rate;  ///< F_SE(u) = se_gain (e^(se_rate u) - 1)
  T pe_gain, pe_rate;  ///< F_PE(dl) = pe_gain (e^(pe_rate dl) - 1)
  T bracket;           ///< width below dl_PE that holds the root for any activation
};
using HillConstants = BasicHillConstants<double>;

/// The bracket is [dl_PE - w, dl_PE] with F_SE(w) = F_CEmax 0.1433 / 0.1074 (the largest F_CE at
/// full activation), widened by 0.01 % + 1e-9 mm.
HillConstants hill_constants(const HillParameters& p) noexcept;

/// Scalar arithmetic for hill_equilibrium (std::exp; the reference).
struct ScalarMath {
  using T = double;
  static double exp(double x) noexcept { return std::exp(std::clamp(x, -700.0, 700.0)); }
};

/// What the residual needs of the sample, computed once per sample: a F_CEmax, and k_v = 2.8 / (T_s
/// V_CE0) with V_CE0 = (a + 1) fast_factor (0 on the first sample: no velocity).
template <class T>
struct HillSampleTerms {
  T aF, k_v;
};

template <class T>
inline HillSampleTerms<T> hill_sample_terms(const BasicHillConstants<T>& c, T a,
                                            double inv_Ts) noexcept {
  return {a * c.F_CEmax, (2.8 * inv_Ts) / ((a + 1.0) * c.fast_factor)};
}

/// r(x) = F_SE(dl - x) - F_CE(x) and dr/dx at x, for length change dl and previous dl_CE `prev`;
/// also returns F_CE(x).
template <class T, class Exp>
inline void hill_residual(const BasicHillConstants<T>& c, const HillSampleTerms<T>& s, T dl, T prev,
                          T x, T& r, T& dr, T& F_CE, Exp exp) noexcept {
  const T z = (x / c.L_CE0 - c.phi_m) * c.inv_phi_v;
  const T f = exp(-0.5 * z * z);
  const T df = -f * z * (c.inv_phi_v / c.L_CE0);
  const T y = s.k_v * (x - prev) + 1.64;
  const T ey = exp(y), emy = exp(-y);
  const T sh = 0.5 * (ey - emy), ch = 0.5 * (ey + emy);
  const T E = exp(-1.3 * sh);
  const T den = 1.0 / (0.1074 + E);
  const T g = 0.1433 * den;
  const T dg = g * den * E * 1.3 * ch * s.k_v;
  F_CE = s.aF * f * g;
  const T es = exp(c.se_rate * (dl - x));
  r = c.se_gain * (es - 1.0) - F_CE;
  dr = -c.se_gain * c.se_rate * es - s.aF * (df * g + f * dg);
}

struct HillSolution {
  double x, F_CE;  ///< dl_CE [mm] and F_CE at the last residual evaluated (within 1e-8 mm of x)
};

/// The safeguarded Newton solve of one sample (scalar). a in (0, 1]; warm is the starting guess
/// (clamped into the bracket [dl - c.bracket, dl]).
HillSolution hill_equilibrium(const HillConstants& c, double a, double dl, double prev,
                              double inv_Ts, double warm) noexcept;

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
