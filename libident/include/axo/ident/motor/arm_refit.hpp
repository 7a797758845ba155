// The full-arm refit (`docs/reference/model.md#the-two-joint-arm`, thesis 7.4): with k_t and b of
// both joints fixed from the single-joint packs, refit the Coulomb level tau_c and the steepness
// sigma of both joints so that the velocities simulated on the assembled arm (friction at motor
// speed) match the two-joint logs. Derivatives by automatic differentiation through the templated
// RK4 arm simulator; scores from the CVODES simulation, before and after the refit.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "axo/ident/io/motor_log.hpp"
#include "axo/ident/motor/joint_motor_fit.hpp"
#include "axo/ident/motor/motor_fit_config.hpp"
#include "axo/ident/motor/motor_pack.hpp"
#include "axo/ident/motor/parameter_estimate.hpp"
#include "axo/models/pack/motor_parameters.hpp"

namespace axo::ident {

struct ArmFitRecord {
  std::string name;
  std::string shoulder_path, elbow_path;
  std::vector<double> time_s;
  std::vector<std::array<double, 2>> current_A;             ///< [k][0 shoulder, 1 elbow]
  std::vector<std::array<double, 2>> velocity_motor_rad_s;  ///< zero offset removed
  std::array<double, 2> theta0_rad{};                       ///< at the first used row
  std::array<AngleUnit, 2> angle_unit{};
  std::array<bool, 2> angle_unit_detected{};
};

/// Reads "SHOULDER_LOG:ELBOW_LOG" pairs; the two files must share their time column.
std::vector<ArmFitRecord> load_arm_records(const std::vector<std::string>& pairs,
                                           AngleUnitChoice unit, const MotorFitConfig& config);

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
  FitStatistics stats;  ///< shoulder.coulomb, shoulder.sigma, elbow.coulomb, elbow.sigma
  ArmScores fit_before, fit_after, validation_before, validation_after;
  std::string solver_report;
};

ArmRefitResult refit_arm(const models::ArmParameters& start, const std::vector<ArmFitRecord>& fit,
                         const std::vector<ArmFitRecord>& validation, const MotorFitConfig& config);

nlohmann::json arm_pack(const ArmRefitResult& r, const MotorFitConfig& config,
                        const Provenance& provenance);
std::string arm_refit_summary(const ArmRefitResult& r);

}  // namespace axo::ident
