// The arm refit's inputs: two-joint log pairs read, screened and cut to the spans usable on both
// channels; the joint packs' priors (their ratios and honest errors, the monitor's lag); the arm
// the refit starts from (the joint packs' motors, the configuration's links).
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "axo/ident/base/parameter_estimate.hpp"
#include "axo/ident/motor/log_screening.hpp"
#include "axo/ident/motor/motor_fit_config.hpp"
#include "axo/models/pack/motor_parameters.hpp"

namespace axo::ident {

struct ArmFitRecord {
  std::string name;
  std::string shoulder_path, elbow_path;
  std::vector<double> time_s;
  std::vector<std::array<double, 2>> current_A;         ///< [k][0 shoulder, 1 elbow], as simulated
  std::vector<std::array<double, 2>> current_logged_A;  ///< as logged
  std::vector<std::array<double, 2>> current_rate_A_s;  ///< rate of the logged current
  std::vector<std::array<double, 2>> velocity_motor_rad_s;  ///< each channel's own zero removed
  std::array<double, 2> velocity_zero_rad_s{};
  std::array<double, 2> theta0_rad{};  ///< at the first used row
  std::array<AngleUnit, 2> angle_unit{};
  std::array<bool, 2> angle_unit_detected{};
};

/// Reads "SHOULDER_LOG:ELBOW_LOG" pairs; the two files must share their time column. Each
/// channel is screened (log_screening.hpp, for its joint) unless the configuration turns it off,
/// and each pair is cut into the spans usable on both channels (an angle out of range is excluded
/// here too: the simulation starts from the logged angles). `screenings` receives each channel's
/// screening (shoulder, elbow per pair) when given. With `check_pairs`, a pair whose first log does
/// not carry the arm's weight is refused as swapped (joint_identity_check.hpp).
std::vector<ArmFitRecord> load_arm_records(const std::vector<std::string>& pairs,
                                           AngleUnitChoice unit, const MotorFitConfig& config,
                                           std::vector<LogScreening>* screenings = nullptr,
                                           bool check_pairs = true);

/// Rebuilds the simulated currents with each joint's monitor time constant [s] (shoulder, elbow).
void apply_current_monitor(std::vector<ArmFitRecord>& records, const std::array<double, 2>& tau_s);

/// What a joint pack knows beyond its parameters: the monitor's time constant and the
/// identifiable ratios with their (honest: the larger) standard errors, null when unknown.
struct JointPackPrior {
  double monitor_tau_s{0.0};
  std::array<double, 4> ratio{};      ///< k_t/J, b/J, tau_c/J, sigma
  std::array<double, 4> std_error{};  ///< 0: no prior (not identifiable or at a bound)
};
JointPackPrior joint_pack_prior(const nlohmann::json& pack, const std::string& path);

/// The arm before the refit: joint packs for the motors, the configuration for the links.
models::ArmParameters arm_from_joint_packs(const nlohmann::json& shoulder,
                                           const std::string& shoulder_path,
                                           const nlohmann::json& elbow,
                                           const std::string& elbow_path,
                                           const MotorFitConfig& config);

}  // namespace axo::ident
