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
// Each sample solves F_SE(dl_PE - x) = F_CE(x) for x = dl_CE[n] by bisection on a bracket that
// always holds a root: at x = dl_PE the tendon is at rest (F_SE = 0 <= F_CE), and at
// x = dl_PE - s the tendon force exceeds the largest possible F_CE (a F_CEmax 0.1433/0.1074).
// It converges to 1e-9 mm in at most 64 halvings and cannot diverge. Every exponent is clamped to
// [-700, 700], so no parameter inside the bounds and no finite angle yields NaN or inf.
// Muscle force F = F_PE + F_CE (MODEL.md section 5).
#pragma once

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
  double F_PEmax_, dL_PEmax_, F_SEmax_, dL_SEmax_;
  double prev_dl_CE_{0.0};
  bool first_{true};
};

}  // namespace axo::models
