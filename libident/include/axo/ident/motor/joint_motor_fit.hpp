// Identification of one joint's motor and friction from bench logs
// (`docs/reference/model.md#one-joint-motor-gear-and-friction`, thesis ch. 6), the thesis's
// two-stage procedure plus a one-stage alternative:
//
// 1. steady-state friction: i = beta w + gamma sgm(w, sigma) on the near-zero-acceleration samples
//    of the smoothed velocity (bounded least squares, Ceres);
// 2. dynamics: k_t, k_f by simulation error with beta, gamma, sigma fixed, each record simulated
//    from its own first velocity (Ceres, derivatives by automatic differentiation through the
//    templated RK4 simulator);
// one stage: k_t, b, tau_c, sigma together by simulation error (k_f pinned to k_t: the split
// k_f x (beta, gamma) is not identifiable).
//
// Scores are NMSE of the velocity re-simulated with CVODES, per record and pooled.
#pragma once

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "axo/ident/base/parameter_estimate.hpp"
#include "axo/ident/io/motor_log.hpp"
#include "axo/ident/motor/joint_records.hpp"
#include "axo/ident/motor/log_screening.hpp"
#include "axo/ident/motor/motor_fit_config.hpp"
#include "axo/models/pack/motor_parameters.hpp"

namespace axo::ident {

struct SteadyStateFit {
  models::FrictionCurrent<double> friction{};
  FitStatistics stats;
  std::size_t samples{};        ///< near-zero-acceleration samples used
  std::size_t total_samples{};  ///< all samples offered
};

SteadyStateFit fit_steady_state_friction(const std::vector<JointFitRecord>& records,
                                         const MotorFitConfig& config);

struct RecordScore {
  std::string name;
  double nmse{};
  double rms_rad_s{};
  std::size_t samples{};
};

struct Scores {
  double pooled_nmse{};
  std::vector<RecordScore> records;
};

/// CVODES re-simulation of each record from its first velocity, driven by the current rebuilt with
/// the monitor time constant `monitor_tau_s`, scored on the velocity (after the driver filter
/// when `sim.driver_filter`).
Scores score_joint(const models::JointMotor<double>& motor,
                   const std::vector<JointFitRecord>& records, const JointVelocitySimulation& sim,
                   double monitor_tau_s = 0.0);

struct JointFitResult {
  models::JointId joint{};
  SteadyStateFit steady;
  FitStatistics dynamic;                ///< k_t, k_f
  models::JointMotorParameters params;  ///< the two-stage result
  Scores fit, validation;
  std::string solver_report;
};

struct OneStageResult {
  /// k_t, viscous, coulomb, sigma (with between-log errors), and the current monitor's time
  /// constant when it is fitted
  FitStatistics stats;
  double monitor_tau_s{};  ///< fitted, or the configured value when not
  std::string solver_report;
  models::JointMotorParameters params;  ///< k_f pinned to k_t
  Scores fit, validation;
};

JointFitResult fit_joint_two_stage(models::JointId joint, const std::vector<JointFitRecord>& fit,
                                   const std::vector<JointFitRecord>& validation,
                                   const MotorFitConfig& config);

/// Starts from `start` (e.g. the two-stage result) when given and from the configuration, and
/// keeps the lower cost. With three or more fit logs (records of one path count as one log) it
/// also fits each log alone to estimate the between-log error.
OneStageResult fit_joint_one_stage(models::JointId joint, const std::vector<JointFitRecord>& fit,
                                   const std::vector<JointFitRecord>& validation,
                                   const MotorFitConfig& config,
                                   const models::JointMotor<double>* start = nullptr);

}  // namespace axo::ident
