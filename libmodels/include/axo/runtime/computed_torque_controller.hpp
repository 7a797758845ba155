// The low-level controller of the AXO-arm (`docs/reference/model.md#the-on-arm-controller`, thesis
// ch. 12): computed-torque PID with feedback linearisation from the pack's model, run at 200 Hz,
// behind the safety layer.
//
//   e = theta_d - theta,  y = K_i int(e) + K_p e + K_v de/dt + theta_d''
//   tau = B^(theta) y + n^(theta, theta'),  i = tau / (N k_t) (+ the current lead, PidGains)
//
// B^ and n^ are libmodels' arm_inertia_matrix and arm_bias_Nm: the same equations the fitter
// identified. The integrator resets on enable and is held (conditional integration, plus a bound)
// while the output saturates, so it cannot wind up (the thesis saw it stick, 15.1).
//
// Safety (independent of the pack, safety_limits.hpp): every current command is clamped to the
// joint's current and torque limits; a command pushing a joint further out of its range of motion
// is zeroed; an emergency stop disables both drivers on the same tick; a non-finite or
// out-of-range sensor reading latches a fault (drivers disabled) until an explicit reset with good
// readings. tick() allocates nothing and throws nothing.
#pragma once

#include <array>
#include <cstdint>
#include <mutex>

#include "axo/runtime/arm_runtime_config.hpp"

namespace axo::runtime {

struct PidGains {
  double k_p{108.0}, k_v{18.0}, k_i{216.0};  ///< thesis Table 12.2 (omega_n = 6, Gamma = 1)
  double integral_limit_rad_s{0.5};          ///< bound on int(e)
  /// The drivers' current lag to compensate [s] (position mode): the current gets the lead
  /// lead (i_ff - i_ff_prev) / tick, where i_ff is the feed-forward along the reference,
  /// B^(theta_d) theta_d'' + n^(theta_d, theta_d'), so the torque the lagging driver makes is the
  /// one the reference needs when it needs it. Along the reference, not the measurement: smooth
  /// (a checked trajectory), and free of the sensors' noise. 0: none (the default; axo-arm's
  /// --current-lead sets it, axo-controller-sim sets it to its simulated drives' lag).
  double current_lead_s{0.0};
  double torque_gain{2.0};  ///< K_tau of the torque mode (thesis ch. 13)
  double admittance_gain{10.0}, admittance_pole_rad_s{10.0};  ///< A(s) = gain / (s + pole)
};

/// position: both joints follow theta_ref (e.g. the bang-bang test trajectory).
/// admittance: the elbow reference comes from the human torque through A(s) = 10 / (s + 10)
///   (elbow integrator off: the reference is re-anchored to the measurement every tick)
///   (thesis 14.4-14.5): dtheta_d = A(s) tau_h, theta_d = theta_meas + T_c dtheta_d,
///   theta_d'' = pole (gain/pole tau_h - dtheta_d); the shoulder follows theta_ref.
/// torque (thesis ch. 13): no elbow position loop; K_tau tau_h is ADDED TO THE TORQUE, tau_elbow =
///   n^ + K_tau tau_h (gravity, friction and coupling compensated, the arm's own inertia kept), not
///   fed in as an acceleration reference y: as y it would be an acceleration per N m, making the
///   elbow feel like an inertia of 1/K_tau = 0.5 kg m^2 instead of its real 0.13 kg m^2, and its
///   units would not be a torque.
enum class ControlMode : std::uint8_t { position, admittance, torque };

struct ControllerInput {
  ControlMode mode{ControlMode::position};
  double human_torque_Nm{0.0};  ///< the estimator's elbow torque (admittance and torque modes)
  std::array<double, 2> theta_rad{}, dtheta_rad_s{};  ///< measured, joint side
  std::array<double, 2> theta_ref_rad{}, dtheta_ref_rad_s{}, ddtheta_ref_rad_s2{};
  bool enable{false};
  bool emergency_stop{false};
  bool reset_fault{false};
};

enum class Fault : std::uint8_t { none, non_finite_sensor, sensor_out_of_range };

struct ControllerOutput {
  std::array<double, 2> current_A{};
  std::array<bool, 2> driver_enabled{};
  std::array<bool, 2> saturated{};
  bool emergency_stopped{false};
  Fault fault{Fault::none};
};

class ComputedTorqueController {
 public:
  /// Throws std::invalid_argument on a null config, a non-positive tick or negative gains.
  ComputedTorqueController(ConfigPtr config, double tick_s = 0.005, PidGains gains = {});

  /// Hands over a new configuration; it takes effect at the start of a later tick, never during
  /// one. May be called from another thread; the previous configuration is released here, not in
  /// tick().
  void request_config(ConfigPtr next);

  ControllerOutput tick(const ControllerInput& in) noexcept;

  const ArmRuntimeConfig& config() const noexcept { return *active_; }
  /// The elbow velocity reference the admittance produced on the last tick [rad/s].
  double admittance_velocity_rad_s() const noexcept { return admittance_velocity_; }
  Fault latched_fault() const noexcept { return fault_; }
  /// The PID's integral of the angle error per joint after the last tick [rad s].
  const std::array<double, 2>& integral_error() const noexcept { return integral_; }
  double tick_s() const noexcept { return tick_s_; }

 private:
  /// The references of one tick, per joint (the elbow's from the admittance in that mode).
  struct References {
    std::array<double, 2> theta, dtheta, ddtheta;
  };
  void take_pending_config() noexcept;
  void latch_faults(const ControllerInput& in) noexcept;
  References references(const ControllerInput& in) noexcept;
  /// Joint j's current `i` within its limits (never further out of the range of motion), with
  /// the integrator advanced by the error `e` while the current is not saturated.
  double limited_current(int j, double i, double e, const ControllerInput& in,
                         bool& saturated) noexcept;

  ConfigPtr active_;
  std::mutex pending_mutex_;
  ConfigPtr pending_, retired_;
  double tick_s_;
  PidGains gains_;
  std::array<double, 2> integral_{};
  std::array<double, 2> previous_feed_forward_A_{};  ///< i_ff of the last tick, for the lead
  bool have_feed_forward_{false};
  double admittance_velocity_{0.0}, admittance_a_{0.0}, admittance_b_{0.0};
  bool was_enabled_{false};
  Fault fault_{Fault::none};
};

}  // namespace axo::runtime
