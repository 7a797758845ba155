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
#include "axo/ident/motor/arm_records.hpp"
#include "axo/ident/motor/joint_motor_fit.hpp"
#include "axo/ident/motor/log_screening.hpp"
#include "axo/ident/motor/motor_fit_config.hpp"
#include "axo/ident/motor/motor_pack.hpp"
#include "axo/models/pack/motor_parameters.hpp"

namespace axo::ident {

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

}  // namespace axo::ident
