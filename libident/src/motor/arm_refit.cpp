#include "axo/ident/motor/arm_refit.hpp"

#include <ceres/ceres.h>
#include <ceres/normal_prior.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "axo/ident/base/residual_correlation.hpp"
#include "axo/ident/io/input_error.hpp"
#include "axo/ident/io/pack_file.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/ident/motor/current_reconstruction.hpp"
#include "axo/ident/motor/joint_identity_check.hpp"
#include "axo/ident/sim/arm_simulation.hpp"
#include "axo/ident/sim/arm_velocity_simulator.hpp"
#include "axo/models/current_monitor.hpp"
#include "axo/models/driver_velocity_filter.hpp"
#include "axo/models/nmse.hpp"
#include "axo/models/pack/motor_parameter_table.hpp"
#include "axo/models/pack/pack_envelope.hpp"
#include "motor/ceres_stop.hpp"
#include "optim/ceres_statistics.hpp"

namespace axo::ident {

namespace fs = std::filesystem;

std::vector<std::array<double, 2>> simulate_arm_velocities(const models::ArmModel<double>& arm,
                                                           const ArmFitRecord& r,
                                                           const JointVelocitySimulation& sim) {
  ArmSimulationOptions opt;
  opt.hold = sim.hold;
  const ArmState x0{r.theta0_rad,
                    {r.velocity_motor_rad_s[0][0] / arm.joints[0].gear_ratio,
                     r.velocity_motor_rad_s[0][1] / arm.joints[1].gear_ratio}};
  const ArmTrajectory tr = simulate_arm(arm, r.time_s, r.current_A, x0, opt);
  std::vector<std::array<double, 2>> w(r.time_s.size());
  const double tau = models::driver_velocity_filter_time_constant_s();
  for (std::size_t k = 0; k < w.size(); ++k)
    for (int j = 0; j < 2; ++j) {
      const double motor = arm.joints[j].gear_ratio * tr.state[k].dtheta_rad_s[j];
      if (!sim.driver_filter || k == 0) {
        w[k][j] = motor;
      } else {
        const double prev = arm.joints[j].gear_ratio * tr.state[k - 1].dtheta_rad_s[j];
        w[k][j] = models::driver_velocity_filter_step_foh(w[k - 1][j], prev, motor,
                                                          r.time_s[k] - r.time_s[k - 1], tau);
      }
    }
  return w;
}

namespace {

/// weight x (simulated - logged) motor-side velocities of both joints, interleaved per sample.
template <class T>
void arm_velocity_residuals(const models::ArmModel<T>& a, const ArmFitRecord& rec,
                            const JointVelocitySimulation& sim, double weight, T* r) {
  const std::size_t n = rec.time_s.size();
  std::vector<std::array<T, 2>> w(n);
  const std::array<double, 2> dq0{rec.velocity_motor_rad_s[0][0] / a.joints[0].gear_ratio,
                                  rec.velocity_motor_rad_s[0][1] / a.joints[1].gear_ratio};
  simulate_arm_velocity(a, rec.time_s.data(), rec.current_A.data(), n, rec.theta0_rad, dq0, sim,
                        w.data());
  for (std::size_t k = 0; k < n; ++k)
    for (int j = 0; j < 2; ++j)
      r[2 * k + j] = T(weight) * (w[k][j] - T(rec.velocity_motor_rad_s[k][j]));
}

struct ArmResidual {
  const ArmFitRecord* rec;
  models::ArmModel<double> base;
  JointVelocitySimulation sim;
  template <class T>
  bool operator()(T const* const* p, T* r) const {
    models::ArmModel<T> a;
    a.links = base.links;
    a.friction_speed = base.friction_speed;
    for (int j = 0; j < 2; ++j) {
      const auto& b = base.joints[j];
      a.joints[j].gear_ratio = b.gear_ratio;
      a.joints[j].inertia_motor_side_kg_m2 = T(b.inertia_motor_side_kg_m2);
      a.joints[j].torque_constant_Nm_per_A = T(b.torque_constant_Nm_per_A);
      a.joints[j].friction = {T(b.friction.viscous_Nm_s_per_rad), p[2 * j][0], p[2 * j + 1][0]};
    }
    arm_velocity_residuals(a, *rec, sim, 1.0, r);
    return true;
  }
};

/// The MAP refit's simulation error. Parameters: the links' mass scale mu (masses and inertias of
/// both links x mu), then per joint the four ratios to J. The equations of motion divided by mu,
/// (J N^2 / mu + M) ddtheta = N (k_t / mu) i - (V + G) - N tau_f / mu, let mu act on the motor
/// side (J, k_t, b, tau_c over mu) with the links as configured: the same dynamics, exactly.
struct ArmMapResidual {
  const ArmFitRecord* rec;
  models::ArmModel<double> base;  ///< J_pack, gear ratios, links
  JointVelocitySimulation sim;
  const double* weight;  ///< 1 / (sigma_r sqrt(inflation)), updated between the passes
  template <class T>
  bool operator()(T const* const* p, T* r) const {
    models::ArmModel<T> a;
    a.links = base.links;
    a.friction_speed = base.friction_speed;
    const T mu = p[0][0];
    for (int j = 0; j < 2; ++j) {
      T const* const* q = p + 1 + 4 * j;  // k_t/J, b/J, tau_c/J, sigma
      const T J = T(base.joints[j].inertia_motor_side_kg_m2) / mu;
      a.joints[j].gear_ratio = base.joints[j].gear_ratio;
      a.joints[j].inertia_motor_side_kg_m2 = J;
      a.joints[j].torque_constant_Nm_per_A = q[0][0] * J;
      a.joints[j].friction = {q[1][0] * J, q[2][0] * J, q[3][0]};
    }
    arm_velocity_residuals(a, *rec, sim, *weight, r);
    return true;
  }
};

/// A log-normal prior on an inertia scale: log(s) / sd.
struct LogScalePrior {
  double sd;
  template <class T>
  bool operator()(const T* s, T* r) const {
    using std::log;
    r[0] = log(s[0]) / T(sd);
    return true;
  }
};

/// Residual scale and autocorrelation inflation of the velocity residuals of `records`.
double residual_weight(ceres::Problem& problem, const std::vector<ceres::ResidualBlockId>& ids,
                       const std::vector<std::size_t>& sizes, double current_weight) {
  ceres::Problem::EvaluateOptions eval;
  eval.residual_blocks = ids;
  std::vector<double> r;
  double cost = 0;
  problem.Evaluate(eval, &cost, &r, nullptr, nullptr);
  // The two joints' residuals are interleaved sample by sample: stride 2 is lag 1 of one joint.
  const ResidualCorrelation correlation = residual_correlation(r, sizes, 2);
  const double var = correlation.sum_of_squares / static_cast<double>(r.size()) /
                     (current_weight * current_weight);
  return 1.0 / std::sqrt(var * correlation.variance_inflation);
}

/// Solves with the arm refit's options; Ctrl-C stops it (ceres_stop.hpp).
void solve_arm(ceres::Problem& problem, ceres::Solver::Summary& summary) {
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  o.max_num_iterations = 100;
  o.function_tolerance = 1e-10;
  o.logging_type = ceres::SILENT;
  StopOnRequest stop;
  o.callbacks.push_back(&stop);
  throw_if_stop_requested();
  ceres::Solve(o, &problem, &summary);
  throw_if_stop_requested();
  if (!summary.IsSolutionUsable()) throw std::runtime_error("arm refit failed: " + summary.message);
}

constexpr int kMapParams = 9;  ///< mu, then per joint k_t/J, b/J, tau_c/J, sigma

/// The bench's knowledge of the ratios as a Gaussian prior; the configured link masses (CAD
/// notes) known to a factor, a log-normal prior on mu.
void add_priors(ceres::Problem& problem, double* q, const std::array<JointPackPrior, 2>& priors,
                const MotorFitConfig& config) {
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 4; ++i)
      if (priors[j].std_error[i] > 0) {
        ceres::Matrix A(1, 1);
        A(0, 0) = 1.0 / priors[j].std_error[i];
        ceres::Vector b(1);
        b(0) = priors[j].ratio[i];
        problem.AddResidualBlock(new ceres::NormalPrior(A, b), nullptr, &q[1 + 4 * j + i]);
      }
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<LogScalePrior, 1, 1>(
                               new LogScalePrior{config.arm_link_mass_scale_prior_log_sd}),
                           nullptr, &q[0]);
}

/// The MAP refit's parameters with their bounds: mu within the configuration's, the ratios a
/// decade either side of the bench values (sigma within the configuration's bounds).
std::vector<ScalarParameter> map_parameters(double* q, const std::array<JointPackPrior, 2>& priors,
                                            const MotorFitConfig& config) {
  const char* joint_name[2] = {"shoulder", "elbow"};
  const char* ratio_name[4] = {"k_t_over_J", "b_over_J", "tau_c_over_J", "sigma"};
  std::vector<ScalarParameter> params;
  params.push_back({"links.mass_scale", &q[0], config.arm_link_mass_scale_lower,
                    config.arm_link_mass_scale_upper});
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 4; ++i) {
      const double v = priors[j].ratio[i];
      double lo = v / 10, hi = v * 10;
      if (i == 3) {
        lo = std::min(config.arm_sigma_lower[j], v);
        hi = std::max(config.arm_sigma_upper[j], v);
      }
      params.push_back(
          {std::string(joint_name[j]) + "." + ratio_name[i], &q[1 + 4 * j + i], lo, hi});
    }
  return params;
}

/// The simulation error is far from quadratic in mu (a joint whose torque is too large for the
/// gravity it meets runs away), so the local refit starts from the best point of a grid over mu,
/// the ratios at the bench values.
double best_mass_scale_on_grid(ceres::Problem& problem,
                               const std::vector<ceres::ResidualBlockId>& ids, double* q,
                               const MotorFitConfig& config) {
  double best = INFINITY, best_mu = 1.0;
  ceres::Problem::EvaluateOptions eval;
  eval.residual_blocks = ids;
  for (double g = config.arm_link_mass_scale_lower; g <= config.arm_link_mass_scale_upper * 1.0001;
       g *= 1.1) {
    q[0] = g;
    double cost = 0;
    problem.Evaluate(eval, &cost, nullptr, nullptr, nullptr);
    if (std::isfinite(cost) && cost < best) {
      best = cost;
      best_mu = g;
    }
  }
  return best_mu;
}

/// Back to the physical form: the joints' J as in their packs, the links' masses and inertias x
/// mu.
models::ArmParameters physical_arm(const models::ArmParameters& start, const double* q) {
  const models::ArmModel<double> base = start.model();
  models::ArmParameters after = start;
  for (auto& l : after.links.link) {
    l.mass_kg *= q[0];
    l.inertia_com_kg_m2 *= q[0];
  }
  for (int j = 0; j < 2; ++j) {
    auto& jp = after.joint[j];
    const double J = base.joints[j].inertia_motor_side_kg_m2;
    const double k_t0 = jp.motor.torque_constant_Nm_per_A;
    jp.motor.torque_constant_Nm_per_A = q[1 + 4 * j] * J;
    jp.motor.friction = {q[2 + 4 * j] * J, q[3 + 4 * j] * J, q[4 + 4 * j]};
    jp.k_f_Nm_per_A *= jp.motor.torque_constant_Nm_per_A / k_t0;
    jp.friction_current = {jp.motor.friction.viscous_Nm_s_per_rad / jp.k_f_Nm_per_A,
                           jp.motor.friction.coulomb_Nm / jp.k_f_Nm_per_A,
                           jp.motor.friction.sigma_s_per_rad};
  }
  return after;
}

ArmRefitResult refit_arm_map(const models::ArmParameters& start,
                             const std::vector<ArmFitRecord>& fit, const MotorFitConfig& config,
                             const std::array<JointPackPrior, 2>& priors) {
  ArmRefitResult out;
  out.map = true;
  const models::ArmModel<double> base = start.model();
  double q[kMapParams];
  q[0] = 1.0;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 4; ++i) q[1 + 4 * j + i] = priors[j].ratio[i];
  ceres::Problem problem;
  std::vector<double*> blocks;
  for (double& v : q) blocks.push_back(&v);
  double weight = 1.0;
  std::vector<ceres::ResidualBlockId> ids;
  std::vector<std::size_t> sizes;
  for (const auto& rec : fit) {
    auto* cost = new ceres::DynamicAutoDiffCostFunction<ArmMapResidual, kMapParams>(
        new ArmMapResidual{&rec, base, config.simulation, &weight});
    for (int b = 0; b < kMapParams; ++b) cost->AddParameterBlock(1);
    cost->SetNumResiduals(static_cast<int>(2 * rec.time_s.size()));
    ids.push_back(problem.AddResidualBlock(cost, nullptr, blocks));
    sizes.push_back(2 * rec.time_s.size());
  }
  add_priors(problem, q, priors, config);
  const std::vector<ScalarParameter> params = map_parameters(q, priors, config);
  apply_bounds(problem, params);
  q[0] = best_mass_scale_on_grid(problem, ids, q, config);
  ceres::Solver::Summary summary;
  for (int pass = 0; pass < 2; ++pass) {
    weight = residual_weight(problem, ids, sizes, weight);
    solve_arm(problem, summary);
  }
  out.solver_report = summary.BriefReport();
  out.stats = parameter_statistics(problem, params, sizes);
  out.after = physical_arm(start, q);
  return out;
}

}  // namespace

ArmScores score_arm(const models::ArmModel<double>& arm, const std::vector<ArmFitRecord>& records,
                    const JointVelocitySimulation& sim) {
  ArmScores s;
  if (records.empty()) return s;
  std::vector<std::vector<double>> meas[2], model[2];
  for (const auto& r : records) {
    const auto w = simulate_arm_velocities(arm, r, sim);
    std::array<double, 2> e{};
    for (int j = 0; j < 2; ++j) {
      std::vector<double> m, h;
      for (std::size_t k = 0; k < w.size(); ++k) {
        m.push_back(r.velocity_motor_rad_s[k][j]);
        h.push_back(w[k][j]);
      }
      e[j] = models::nmse_fitness(m, h);
      meas[j].push_back(std::move(m));
      model[j].push_back(std::move(h));
    }
    s.records.emplace_back(r.name, e);
  }
  std::vector<std::span<const double>> all_m, all_h;
  for (int j = 0; j < 2; ++j) {
    std::vector<std::span<const double>> jm, jh;
    for (std::size_t r = 0; r < records.size(); ++r) {
      jm.emplace_back(meas[j][r]);
      jh.emplace_back(model[j][r]);
      all_m.emplace_back(meas[j][r]);
      all_h.emplace_back(model[j][r]);
    }
    s.joint_nmse[j] = models::nmse_fitness_pooled(jm, jh);
  }
  s.pooled_nmse = models::nmse_fitness_pooled(all_m, all_h);
  return s;
}

namespace {

/// The thesis's refit: tau_c and sigma of both joints, k_t and b kept.
ArmRefitResult refit_arm_coulomb(const models::ArmParameters& start,
                                 const std::vector<ArmFitRecord>& fit,
                                 const MotorFitConfig& config) {
  ArmRefitResult out;
  out.map = false;
  const models::ArmModel<double> base = start.model();
  double p[4] = {base.joints[0].friction.coulomb_Nm, base.joints[0].friction.sigma_s_per_rad,
                 base.joints[1].friction.coulomb_Nm, base.joints[1].friction.sigma_s_per_rad};
  for (int j = 0; j < 2; ++j) {  // start inside the bounds
    p[2 * j] = std::clamp(p[2 * j], config.arm_coulomb_lower[j], config.arm_coulomb_upper[j]);
    p[2 * j + 1] = std::clamp(p[2 * j + 1], config.arm_sigma_lower[j], config.arm_sigma_upper[j]);
  }
  ceres::Problem problem;
  std::vector<std::size_t> sizes;
  for (const auto& rec : fit) {
    auto* cost = new ceres::DynamicAutoDiffCostFunction<ArmResidual, 4>(
        new ArmResidual{&rec, base, config.simulation});
    for (int b = 0; b < 4; ++b) cost->AddParameterBlock(1);
    cost->SetNumResiduals(static_cast<int>(2 * rec.time_s.size()));
    problem.AddResidualBlock(cost, nullptr, {&p[0], &p[1], &p[2], &p[3]});
    sizes.push_back(2 * rec.time_s.size());
  }
  const std::vector<ScalarParameter> params{
      {"shoulder.coulomb_motor_side", &p[0], config.arm_coulomb_lower[0],
       config.arm_coulomb_upper[0]},
      {"shoulder.sigma", &p[1], config.arm_sigma_lower[0], config.arm_sigma_upper[0]},
      {"elbow.coulomb_motor_side", &p[2], config.arm_coulomb_lower[1], config.arm_coulomb_upper[1]},
      {"elbow.sigma", &p[3], config.arm_sigma_lower[1], config.arm_sigma_upper[1]}};
  apply_bounds(problem, params);
  ceres::Solver::Summary summary;
  solve_arm(problem, summary);
  out.solver_report = summary.BriefReport();
  out.stats = parameter_statistics(problem, params, sizes);
  out.after = start;
  for (int j = 0; j < 2; ++j) {
    auto& jp = out.after.joint[j];
    jp.motor.friction.coulomb_Nm = p[2 * j];
    jp.motor.friction.sigma_s_per_rad = p[2 * j + 1];
    jp.friction_current.gamma_A = p[2 * j] / jp.k_f_Nm_per_A;
    jp.friction_current.sigma_s_per_rad = p[2 * j + 1];
  }
  return out;
}

}  // namespace

ArmRefitResult refit_arm(const models::ArmParameters& start, const std::vector<ArmFitRecord>& fit,
                         const std::vector<ArmFitRecord>& validation, const MotorFitConfig& config,
                         const std::array<JointPackPrior, 2>& priors) {
  if (fit.empty()) throw std::invalid_argument("refit_arm: no fit records");
  std::array<JointPackPrior, 2> pr = priors;
  for (int j = 0; j < 2; ++j)
    if (pr[j].ratio[0] == 0.0) {  // no pack knowledge given: the start's ratios, no prior
      const auto& m = start.joint[j].motor;
      const double J = m.inertia_motor_side_kg_m2;
      pr[j].ratio = {m.torque_constant_Nm_per_A / J, m.friction.viscous_Nm_s_per_rad / J,
                     m.friction.coulomb_Nm / J, m.friction.sigma_s_per_rad};
    }
  ArmRefitResult out = config.arm_refit_map ? refit_arm_map(start, fit, config, pr)
                                            : refit_arm_coulomb(start, fit, config);
  out.before = start;
  out.monitor_tau_s = {pr[0].monitor_tau_s, pr[1].monitor_tau_s};
  out.fit_before = score_arm(out.before.model(), fit, config.simulation);
  out.fit_after = score_arm(out.after.model(), fit, config.simulation);
  out.validation_before = score_arm(out.before.model(), validation, config.simulation);
  out.validation_after = score_arm(out.after.model(), validation, config.simulation);
  return out;
}

}  // namespace axo::ident
