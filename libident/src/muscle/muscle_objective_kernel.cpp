// The SIMD half of muscle_objective.hpp. Compiled with -march=native when AXO_NATIVE_KERNEL is on
// (the default); GCC's generic vector types lower to whatever the build machine has (one AVX-512
// register holds the 8 lanes here). Everything in this file is internal except
// run_kernel_exercise.
#include "muscle/muscle_objective_kernel.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>

#include "axo/models/emg_chain.hpp"
#include "axo/models/hill_muscle.hpp"

namespace axo::ident {

namespace {

constexpr std::size_t L = kObjectiveLanes;
typedef double vd __attribute__((vector_size(L * sizeof(double))));
typedef std::int64_t vl __attribute__((vector_size(L * sizeof(double))));

inline vd splat(double v) { return vd{} + v; }

/// exp(clamp(x, -700, 700)), branch-free: x = k ln2 + r with |r| <= ln2/2 (k rounded by the
/// 1.5 2^52 shifter, ln2 split in two for an exact k ln2), e^r by its Taylor series to r^13
/// (truncation below 2e-17 relative), 2^k written into the exponent bits.
inline vd vexp(vd x) {
  x = x < -700.0 ? splat(-700.0) : x;
  x = x > 700.0 ? splat(700.0) : x;
  const double shifter = 6755399441055744.0;  // 1.5 * 2^52
  const vd t = x * 1.4426950408889634 + shifter;
  const vd k = t - shifter;
  const vd r = (x - k * 6.93147180369123816490e-01) - k * 1.90821492927058770002e-10;
  // Estrin's scheme (short dependency chains) for sum_k r^k / k!, k = 0..13.
  const vd r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
  const vd p01 = 1.0 + r, p23 = 0.5 + r * (1.0 / 6.0), p45 = 1.0 / 24.0 + r * (1.0 / 120.0),
           p67 = 1.0 / 720.0 + r * (1.0 / 5040.0), p89 = 1.0 / 40320.0 + r * (1.0 / 362880.0),
           pab = 1.0 / 3628800.0 + r * (1.0 / 39916800.0),
           pcd = 1.0 / 479001600.0 + r * (1.0 / 6227020800.0);
  const vd p03 = p01 + r2 * p23, p47 = p45 + r2 * p67, p8b = p89 + r2 * pab;
  const vd p07 = p03 + r4 * p47, p8d = p8b + r4 * pcd;
  const vd p = p07 + r8 * p8d;
  vl ki;
  vl magic;
  vd shift = splat(shifter);
  std::memcpy(&ki, &t, sizeof ki);
  std::memcpy(&magic, &shift, sizeof magic);
  const vl bits = ((ki - magic) + 1023) << 52;
  vd scale;
  std::memcpy(&scale, &bits, sizeof scale);
  return p * scale;
}

struct VectorExp {
  vd operator()(vd x) const { return vexp(x); }
};

inline bool any(vl m) {
  for (std::size_t l = 0; l < L; ++l)
    if (m[l]) return true;
  return false;
}

/// Per muscle, the lanes' parameters.
struct LaneMuscle {
  models::BasicHillConstants<vd> c;
  vd alpha, beta1, beta2, A, inv_expm1_A;
  vl small_A;
  std::size_t delay[L];
};

LaneMuscle lane_muscle(const double* const* x, std::size_t count, std::size_t m, double Ts) {
  LaneMuscle lm{};
  for (std::size_t l = 0; l < L; ++l) {
    const models::HillParameters hp = models::hill_parameters_from(
        x[l < count ? l : 0] + models::hill_index(m, models::HillParameter::C1));
    const models::HillConstants c = models::hill_constants(hp);
    lm.c.L_CE0[l] = c.L_CE0;
    lm.c.phi_m[l] = c.phi_m;
    lm.c.inv_phi_v[l] = c.inv_phi_v;
    lm.c.F_CEmax[l] = c.F_CEmax;
    lm.c.fast_factor[l] = c.fast_factor;
    lm.c.se_gain[l] = c.se_gain;
    lm.c.se_rate[l] = c.se_rate;
    lm.c.pe_gain[l] = c.pe_gain;
    lm.c.pe_rate[l] = c.pe_rate;
    lm.c.bracket[l] = c.bracket;
    // ExcitationFilter and muscle_activation, lane by lane.
    lm.beta1[l] = hp.C1 + hp.C2;
    lm.beta2[l] = hp.C1 * hp.C2;
    lm.alpha[l] = 1.0 + lm.beta1[l] + lm.beta2[l];
    lm.delay[l] = static_cast<std::size_t>(std::round(hp.d_s / Ts));
    lm.A[l] = hp.A;
    lm.small_A[l] = std::abs(hp.A) < 1e-6 ? -1 : 0;
    lm.inv_expm1_A[l] = 1.0 / std::expm1(hp.A);
  }
  return lm;
}

/// One muscle's state per lane.
struct LaneState {
  vd v1{}, v2{}, x{}, dl{};
};

}  // namespace

namespace {

/// The kernel, instantiated twice: without the per-muscle shares it is the very code it was
/// before they existed (the torque's sum contracts into fused multiply-adds, so keeping it apart
/// keeps every earlier result to the last bit).
/// The Hill equilibrium of one muscle at one sample, lane by lane: the safeguarded Newton of
/// hill_equilibrium (models/hill_muscle.hpp) from the previous sample's state. Returns F_CE (0
/// where the activation is 0) and advances the contractile element's x. Forced inline: the
/// kernel is this loop's one caller, and its code (its fused multiply-adds) stays as it was.
[[gnu::always_inline]] inline vd hill_force(const LaneMuscle& p, const LaneState& s, std::size_t n,
                                            double dl, vd a, double inv_Ts, vd& x_out) {
  const vd zero{};
  const vd dlv = splat(dl);
  const vd warm = n == 0 ? dlv - 0.5 * p.c.bracket : dlv - (s.dl - s.x);
  vd lo = dlv - p.c.bracket, hi = dlv;
  vd xx = warm < lo ? lo : warm;
  xx = xx > hi ? hi : xx;
  vl active = a > 0.0;
  const models::HillSampleTerms<vd> terms = models::hill_sample_terms(p.c, a, inv_Ts);
  vd F_CE{};
  for (int it = 0; it < models::kHillMaxIterations && any(active); ++it) {
    vd r, dr, F;
    models::hill_residual(p.c, terms, dlv, s.x, xx, r, dr, F, VectorExp{});
    F_CE = active ? F : F_CE;
    const vl pos = r > 0.0;
    lo = (active & pos) ? xx : lo;
    hi = (active & ~pos) ? xx : hi;
    const vd newton = r / dr;
    const vd abs_newton = newton < 0.0 ? -newton : newton;
    const vl converged = (dr < 0.0) & (abs_newton <= models::kHillStepTolerance);
    vd next = xx - newton;
    const vl newton_ok = (dr < 0.0) & (next > lo) & (next < hi);
    next = (converged | newton_ok) ? next : 0.5 * (lo + hi);
    const vd step = next - xx;
    const vd abs_step = step < 0.0 ? -step : step;
    const vl done = converged | (abs_step <= models::kHillStepTolerance);
    xx = active ? next : xx;
    active = active & ~done;
  }
  const vl on = a > 0.0;
  x_out = on ? xx : dlv;
  return on ? F_CE : zero;
}

template <bool kPerMuscle>
void kernel_exercise(const KernelExercise& e, std::size_t first, std::size_t last,
                     const double* const* x, std::size_t count, double Ts, LaneTorqueSink& sink) {
  LaneMuscle lm[models::kMaxMuscles];
  LaneState st[models::kMaxMuscles];
  for (std::size_t m = first; m < last; ++m) lm[m] = lane_muscle(x, count, m, Ts);
  const vd zero{}, one = splat(1.0);
  double tau_out[models::kMaxMuscles * L];
  for (std::size_t n = 0; n < e.samples; ++n) {
    const double inv_Ts = n == 0 ? 0.0 : 1.0 / Ts;
    vd tau{};
    for (std::size_t m = first; m < last; ++m) {
      const LaneMuscle& p = lm[m];
      LaneState& s = st[m];
      // Excitation filter: v = alpha psi[n - d] - beta1 v1 - beta2 v2.
      const double* psi = e.psi_padded[m].data() + models::kMaxDelaySamples + n;
      vd delayed;
      for (std::size_t l = 0; l < L; ++l)
        delayed[l] = psi[-static_cast<std::ptrdiff_t>(p.delay[l])];
      const vd v = p.alpha * delayed - p.beta1 * s.v1 - p.beta2 * s.v2;
      s.v2 = s.v1;
      s.v1 = v;
      // Activation, clamped to [0, 1] (NaN to 0).
      vd a = (vexp(p.A * v) - 1.0) * p.inv_expm1_A;
      a = p.small_A ? v : a;
      a = a > 0.0 ? a : zero;
      a = a < 1.0 ? a : one;
      // Hill equilibrium: the safeguarded Newton of hill_equilibrium, lane by lane.
      const double dl = e.dl_mm[m][n];
      const vd dlv = splat(dl);
      vd xx;
      const vd F_CE = hill_force(p, s, n, dl, a, inv_Ts, xx);
      const vd F_PE = p.c.pe_gain * (vexp(p.c.pe_rate * dl) - 1.0);
      if constexpr (kPerMuscle) {
        const vd tau_m = (F_PE + F_CE) * e.arm_m[m][n];
        if (n >= e.window_start)
          for (std::size_t l = 0; l < L; ++l) tau_out[m * L + l] = tau_m[l];
      } else {
        tau += (F_PE + F_CE) * e.arm_m[m][n];
      }
      s.x = xx;
      s.dl = dlv;
    }
    if (n >= e.window_start) {
      if constexpr (!kPerMuscle)
        for (std::size_t l = 0; l < L; ++l) tau_out[l] = tau[l];
      sink(n - e.window_start, tau_out);
    }
  }
}

}  // namespace

void run_kernel_exercise(const KernelExercise& e, std::size_t muscles, const double* const* x,
                         std::size_t count, double Ts, LaneTorqueSink& sink) {
  if (sink.per_muscle())
    kernel_exercise<true>(e, 0, muscles, x, count, Ts, sink);
  else
    kernel_exercise<false>(e, 0, muscles, x, count, Ts, sink);
}

void run_kernel_exercise_muscle(const KernelExercise& e, std::size_t muscle, const double* const* x,
                                std::size_t count, double Ts, LaneTorqueSink& sink) {
  kernel_exercise<false>(e, muscle, muscle + 1, x, count, Ts, sink);
}

}  // namespace axo::ident
