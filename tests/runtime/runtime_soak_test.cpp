// The runtime under fault: the estimator and the controller driven for 10^6 ticks
// (about 83 simulated minutes at 200 Hz) with injected faults: EMG dropouts and bursts, saturated
// EMG, sensor spikes, NaN, stuck readings, clock jumps (forward and back), e-stop toggling, mode
// changes and pack swaps. After every tick: the commanded current never exceeds the compiled-in
// limit for the active pack's k_t (so the output torque never exceeds
// docs/reference/model.md#the-on-arm-controller's), an e-stop or a latched fault commands zero with
// the drivers off on the same tick, a fault clears only on a reset with good readings, the estimate
// stays finite, and nothing is allocated.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "axo/ident/base/random_stream.hpp"
#include "axo/ident/io/pack_file.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/ident/synth/bundled_dataset.hpp"
#include "axo/models/pack/pack_checksum.hpp"
#include "axo/runtime/computed_torque_controller.hpp"
#include "axo/runtime/muscle_runtime_config.hpp"
#include "axo/runtime/safety_limits.hpp"
#include "axo/runtime/torque_estimator.hpp"
#include "support/allocation_counter.hpp"
#include "support/golden.hpp"

using namespace axo;
using namespace axo::runtime;

namespace {

ConfigPtr arm_pack(std::optional<double> elbow_kt, const std::string& name) {
  nlohmann::json p = {{"format", "axo-pack"},
                      {"version", 1},
                      {"kind", "arm"},
                      {"parameters", models::to_json(ident::reference_truth())}};
  if (elbow_kt) p["parameters"]["joints"]["elbow"]["k_t"] = *elbow_kt;
  return load_arm_pack(models::seal_pack(p), name);
}

}  // namespace

TEST(RuntimeSoak, AMillionTicksOfInjectedFaultsNeverBreakTheLimits) {
  // Two packs to swap between: the reference arm and one whose small k_t asks for more current.
  const ConfigPtr packs[2] = {arm_pack(std::nullopt, "a"), arm_pack(0.02, "b")};
  const MuscleConfigPtr wearer = load_muscle_pack(
      ident::read_pack_file(
          (test::source_dir() / "datasets/synthetic/wearer/truth.pack.json").string()),
      "truth");
  ComputedTorqueController ctl(packs[0]);
  TorqueEstimator est(wearer);
  ident::RandomStream rng(2026);

  constexpr long kTicks = 1'000'000;
  constexpr double kTick = 0.005;
  long violations = 0, first_violation = -1, faults_seen = 0, estops = 0, swaps = 0;
  int active = 0;
  auto violate = [&](long k, int where) {
    if (violations++ == 0) first_violation = k;
    if (violations < 4) std::printf("violation (check %d) at tick %ld\n", where, k);
  };
  ControllerInput in;
  in.enable = true;
  double clock = 0.0, human = 0.0;
  std::array<double, 2> stuck{0.5, 0.8};
  int dropout = 0, stuck_for = 0, estop_for = 0;
  const long before = axo::test::allocations();
  for (long k = 0; k < kTicks; ++k) {
    const double t = static_cast<double>(k) * kTick;
    // The EMG side: two samples per 10 ms packet, with dropouts, bursts, saturation and clock
    // jumps of the Myo's stamps.
    clock += kTick;
    if (rng.uniform() < 1e-5) clock += rng.uniform(-0.5, 2.0);  // clock jump
    if (dropout > 0) {
      --dropout;
    } else if (rng.uniform() < 2e-4) {
      dropout = static_cast<int>(rng.uniform(10, 600));  // 50 ms to 3 s without EMG
    } else {
      const int burst = rng.uniform() < 1e-3 ? 50 : 1;  // a burst of delayed packets at once
      for (int b = 0; b < burst; ++b)
        for (int band = 0; band < 2; ++band) {
          std::array<int, 8> pods{};
          for (int& p : pods)
            p = rng.uniform() < 0.01 ? (rng.uniform() < 0.5 ? -128 : 127)
                                     : static_cast<int>(rng.uniform(-40, 40));
          est.push_emg(band, clock, pods);
        }
    }
    // Sensors: a slow movement inside the range, with spikes, NaN and stuck values.
    std::array<double, 2> th{0.6 + 0.4 * std::sin(0.3 * t), 1.2 + 0.8 * std::sin(0.5 * t)};
    std::array<double, 2> w{0.12 * std::cos(0.3 * t), 0.4 * std::cos(0.5 * t)};
    if (stuck_for > 0) {
      --stuck_for;
      th = stuck;
    } else if (rng.uniform() < 1e-4) {
      stuck_for = static_cast<int>(rng.uniform(10, 400));
      stuck = th;
    }
    const double u = rng.uniform();
    bool bad_reading = false;
    if (u < 2e-5) {
      th[1] = NAN;
      bad_reading = true;
    } else if (u < 4e-5) {
      th[0] = 7.0;  // a spike no joint can reach
      bad_reading = true;
    } else if (u < 6e-5) {
      w[1] = 1e6;
      bad_reading = true;
    }
    if (k % 2 == 0) {
      human = est.grid_step(clock, th[1] * 180.0 / 3.14159265358979, 20.0);
      if (!std::isfinite(human)) violate(k, 1);  // the estimator never passes a NaN on
    }
    // A broken torque estimate reaching the controller (another estimator, a bad link).
    const double human_in = rng.uniform() < 1e-5 ? INFINITY : human;
    const bool bad = bad_reading || !std::isfinite(human_in);
    // Operator: e-stop toggling, resets, mode changes, pack swaps.
    if (estop_for > 0)
      --estop_for;
    else if (rng.uniform() < 5e-5)
      estop_for = static_cast<int>(rng.uniform(1, 200));
    in.emergency_stop = estop_for > 0;
    in.reset_fault = rng.uniform() < 2e-3;
    if (k % 20000 == 0) in.mode = static_cast<ControlMode>(static_cast<int>(rng.uniform(0, 2.999)));
    if (k % 100000 == 50000) {
      active = 1 - active;
      ctl.request_config(packs[active]);  // takes effect at the next tick
      ++swaps;
    }
    in.theta_rad = th;
    in.dtheta_rad_s = w;
    in.theta_ref_rad = {0.6 + 0.5 * std::sin(0.2 * t), 1.0 + std::sin(0.25 * t)};
    in.human_torque_Nm = human_in;
    const Fault before_tick = ctl.latched_fault();
    const ControllerOutput o = ctl.tick(in);
    // Limits for the pack the tick ran with.
    const ArmRuntimeConfig& cfg = ctl.config();
    for (int j = 0; j < 2; ++j) {
      const auto& jp = cfg.model.joints[j];
      const double limit = max_current_command_A(j, jp.torque_constant_Nm_per_A, jp.gear_ratio);
      if (!(std::abs(o.current_A[j]) <= limit + 1e-12)) violate(k, 2);
      if (!(std::abs(o.current_A[j]) * jp.torque_constant_Nm_per_A * jp.gear_ratio <=
            kSafetyLimits[j].max_output_torque_Nm + 1e-9))
        violate(k, 3);
      if (std::abs(o.current_A[j]) > kSafetyLimits[j].max_current_A + 1e-12) violate(k, 4);
    }
    if (in.emergency_stop) {
      ++estops;
      if (o.driver_enabled[0] || o.driver_enabled[1] || o.current_A[0] != 0 || o.current_A[1] != 0)
        violate(k, 5);
    }
    if (bad && o.fault == Fault::none) violate(k, 6);  // a bad reading latches on its own tick
    if (o.fault != Fault::none) {
      ++faults_seen;
      if (o.driver_enabled[0] || o.driver_enabled[1] || o.current_A[0] != 0 || o.current_A[1] != 0)
        violate(k, 7);
    }
    // Latching: a fault present before the tick clears only with a reset and good readings.
    if (before_tick != Fault::none && o.fault == Fault::none && (!in.reset_fault || bad))
      violate(k, 8);
  }
  const long allocated = axo::test::allocations() - before;
  std::printf("%ld ticks: %ld with a fault latched, %ld under e-stop, %ld pack swaps\n", kTicks,
              faults_seen, estops, swaps);
  EXPECT_EQ(violations, 0) << "first at tick " << first_violation;
  EXPECT_EQ(allocated, 0);
  EXPECT_GT(faults_seen, 100);  // the faults were really injected
  EXPECT_GT(estops, 100);
  EXPECT_EQ(swaps, 10);
}
