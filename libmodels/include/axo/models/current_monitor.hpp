// The ESCON driver's current monitor: what the logger records as "current" is the driver's
// "actual current averaged" output, a first-order low-pass of the motor current, while the current
// loop itself is fast (kHz bandwidth). A model driven by the logged current sees the torque late;
// undoing the monitor's filter gives the current that acted on the motor:
//
//   tau_m di_log/dt = i_motor - i_log   =>   i_motor = i_log + tau_m di_log/dt
//
// tau_m = 0 means the logged current is the motor's own. The time constant is identified from the
// bench logs (axo-fit-motor's one-stage fit), not assumed (`docs/reference/model.md`).
#pragma once

namespace axo::models {

/// The motor current behind a monitor reading `logged_A` that changes at `rate_A_s`.
template <class T>
T motor_current_from_monitor(const T& logged_A, const T& rate_A_s, const T& time_constant_s) {
  return logged_A + time_constant_s * rate_A_s;
}

}  // namespace axo::models
