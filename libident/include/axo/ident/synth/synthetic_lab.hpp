// The simulated laboratory: runs an identification experiment on a model with known parameters
// and writes what the lab's logger would have written (`docs/reference/formats.md#motor-logs`),
// with the measurement effects of MeasurementModel.
//
// The plant is the libmodels physics plus the two effects the identification model leaves out on
// purpose: the driver's current lag (the logged current is a first-order lag of the command) and
// the 5 Hz "averaged speed" filter in front of the velocity output. Row timing follows the real
// logs: input row k is applied right after motor row k is measured; motor1 and the input have N
// rows, motor2 N - 1.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "axo/ident/io/input_log.hpp"
#include "axo/ident/io/motor_log.hpp"
#include "axo/ident/sim/measurement_model.hpp"
#include "axo/ident/synth/excitation_signals.hpp"
#include "axo/models/arm_dynamics.hpp"
#include "axo/models/joint_motor.hpp"

namespace axo::ident {

/// The three files of one test, as text, plus a line for the dataset's README.
struct SyntheticTest {
  std::string
      name;  ///< e.g. "rs_60_0.1": files motor1_<name>.log, motor2_<name>.log, input_<name>.log
  std::string motor1_log;
  std::string motor2_log;
  std::string input_log;
  std::string description;
  double angle_min_deg[2]{}, angle_max_deg[2]{};  ///< true angle range (motor1, motor2 channel)
};

/// One joint on the bench (horizontal, no gravity) on motor1; motor2 is an unconnected input.
struct BenchTestSpec {
  std::string name;
  std::shared_ptr<ExcitationSignal> command;
  CurrentCommandMapping mapping{};
  double duration_s{60.0};
  double initial_angle_deg{90.0};
};

/// The current offset of a bench test's command [A] when none is given: enough to overcome the
/// joint's Coulomb friction and gravity (0.4 elbow, 1.0 shoulder).
double default_bench_offset_A(models::JointId joint);

SyntheticTest simulate_bench_test(const models::JointMotor<double>& truth,
                                  const BenchTestSpec& spec, const MeasurementModel& meas,
                                  std::uint64_t seed);

/// The assembled arm (vertical plane): motor1 drives the elbow, motor2 the shoulder (as in the real
/// both/ logs); angles are written in degrees.
struct ArmTestSpec {
  std::string name;
  std::shared_ptr<ExcitationSignal> shoulder_command, elbow_command;
  CurrentCommandMapping shoulder_mapping{3.0, 0.0}, elbow_mapping{1.0, 0.0};
  double duration_s{30.0};
  double initial_angle_deg[2]{45.0, 30.0};  ///< shoulder, elbow
};

SyntheticTest simulate_arm_test(const models::ArmModel<double>& truth, const ArmTestSpec& spec,
                                const MeasurementModel& meas, std::uint64_t seed);

}  // namespace axo::ident
