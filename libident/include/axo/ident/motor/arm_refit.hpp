// The full-arm refit (`docs/reference/model.md#the-two-joint-arm`, thesis 7.4) from the two joint
// packs and two-joint logs. Derivatives by automatic differentiation through the templated RK4 arm
// simulator; scores from the CVODES simulation, before and after the refit.
//
// - `map` (the default): the bench packs identify only ratios to the inertia J (k_t/J, b/J,
//   tau_c/J, sigma); on the assembled arm these meet the links' gravity and inertia, whose masses
//   come from CAD notes. The refit frees the links' mass scale mu (both links' masses and
//   inertias x mu; on the real arm the CAD masses are too light) and refits the ratios under a
//   Gaussian prior from the bench packs (their estimates, the larger of their standard errors):
//   a maximum a posteriori fit, the velocity residuals weighted by their variance inflated for
//   autocorrelation (two passes, empirical Bayes).
// - `coulomb`: the thesis's refit of tau_c and sigma only, k_t and b fixed.
// The currents are rebuilt with each joint pack's current-monitor time constant.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "axo/ident/base/parameter_estimate.hpp"
#include "axo/ident/io/motor_log.hpp"
#include "axo/ident/motor/joint_motor_fit.hpp"
#include "axo/ident/motor/log_screening.hpp"
#include "axo/ident/motor/motor_fit_config.hpp"
#include "axo/ident/motor/motor_pack.hpp"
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

/// CVODES re-simulation of one record: motor-side velocities [k][0 shoulder, 1 elbow], after the
/// driver filter when sim.driver_filter.
std::vector<std::array<double, 2>> simulate_arm_velocities(const models::ArmModel<double>& arm,
                                                           const ArmFitRecord& record,
                                                           const JointVelocitySimulation& sim);

struct ArmScores {
  double pooled_nmse{};                ///< both joints, all records concatenated
  std::array<double, 2> joint_nmse{};  ///< per joint, records concatenated
  std::vector<std::pair<std::string, std::array<double, 2>>> records;  ///< per record and joint
};

ArmScores score_arm(const models::ArmModel<double>& arm, const std::vector<ArmFitRecord>& records,
                    const JointVelocitySimulation& sim);

struct ArmRefitResult {
  models::ArmParameters before, after;
  /// map: links.mass_scale, then per joint k_t_over_J, b_over_J, tau_c_over_J, sigma; coulomb:
  /// shoulder.coulomb, shoulder.sigma, elbow.coulomb, elbow.sigma
  FitStatistics stats;
  bool map{true};
  std::array<double, 2> monitor_tau_s{};
  ArmScores fit_before, fit_after, validation_before, validation_after;
  std::string solver_report;
};

/// `priors` from the joint packs (joint_pack_prior); the records' currents must already be
/// rebuilt with the priors' monitor time constants (apply_current_monitor).
ArmRefitResult refit_arm(const models::ArmParameters& start, const std::vector<ArmFitRecord>& fit,
                         const std::vector<ArmFitRecord>& validation, const MotorFitConfig& config,
                         const std::array<JointPackPrior, 2>& priors = {});

/// `logs`: the screening of each channel (recorded as the pack's `logs`).
nlohmann::json arm_pack(const ArmRefitResult& r, const MotorFitConfig& config,
                        const Provenance& provenance,
                        const nlohmann::json& logs = nlohmann::json::array());
std::string arm_refit_summary(const ArmRefitResult& r);

}  // namespace axo::ident
