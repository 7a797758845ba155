// A simulated wearer for closed-loop tests of the arm's upper layers (axo-controller-sim): a person
// who wants the elbow at an intended angle, drives their muscles to get there, and whose Myo bands
// record the EMG of that drive.
//
// The person is a feedback controller on their own elbow (PID on the intended angle, with the
// delay and dynamics of their muscles), producing a drive u; the flexors get max(u, 0), the
// triceps max(-u, 0), every pod a 3 % background. The EMG is made as in the simulated calibration
// session (synthetic_session.hpp): per pod zero-mean noise whose amplitude follows the drive, int8
// with saturation, two samples per Bluetooth packet every 20-30 ms. The torque their muscles put on
// the elbow is what the muscle model (`docs/reference/model.md#emg-to-muscle-activation`) makes of
// that EMG with the wearer's true parameters, through the same streaming chain as the on-arm
// estimator (torque_estimator.hpp), so an estimator running the same pack sees exactly the truth
// and one running a calibrated pack sees the calibration error.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "axo/arm/emg_source.hpp"
#include "axo/ident/base/random_stream.hpp"
#include "axo/ident/sim/arm_simulation.hpp"
#include "axo/runtime/torque_estimator.hpp"

namespace axo::ident {

struct WearerGains {
  double k_p{0.12}, k_i{0.04}, k_d{0.01};  ///< drive per rad, per rad s, per rad/s
  double background{0.005};                ///< drive of every pod at rest
};

class SimulatedWearer {
 public:
  /// `truth`: the wearer's muscles, channels and EMG rate.
  SimulatedWearer(runtime::MuscleConfigPtr truth, std::uint64_t seed, WearerGains gains = {});

  /// Lives until plant time t with the arm in state s, wanting the elbow at intent (rad, rad/s):
  /// records the EMG packets due by then and returns the elbow torque of the muscles [N m].
  double advance(double t_s, const ArmState& s, double intent_rad, double intent_rad_s);
  /// Hands the EMG rows recorded since the last call to `sink`, in time order.
  void drain(const std::function<void(const arm::EmgRow&)>& sink);

 private:
  runtime::MuscleConfigPtr truth_;
  RandomStream rng_;
  WearerGains gains_;
  runtime::TorqueEstimator muscles_;
  std::vector<arm::EmgRow> pending_;
  double next_packet_s_{0.0}, next_grid_s_{0.0}, integral_{0.0}, last_t_{0.0};
  double drive_{0.0}, torque_{0.0};
};

}  // namespace axo::ident
