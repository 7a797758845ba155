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

std::vector<ArmFitRecord> load_arm_records(const std::vector<std::string>& pairs,
                                           AngleUnitChoice unit, const MotorFitConfig& config,
                                           std::vector<LogScreening>* screenings,
                                           bool check_pairs) {
  std::vector<ArmFitRecord> out;
  for (const auto& pair : pairs) {
    const auto colon = pair.find(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == pair.size())
      throw std::invalid_argument("'" + pair + "': expected SHOULDER_LOG:ELBOW_LOG");
    const std::string shoulder_path = pair.substr(0, colon), elbow_path = pair.substr(colon + 1);
    const MotorLog s = read_motor_log(shoulder_path, unit);
    const MotorLog e = read_motor_log(elbow_path, unit);
    for (const MotorLog* l : {&s, &e})
      if (looks_unconnected(*l))
        throw InputError(l->path, 0,
                         "this channel looks unconnected (angle still while the velocity floats)");
    const std::size_t n = std::min(s.size(), e.size());
    if (n < config.skip_first_rows + 50)
      throw InputError(shoulder_path, 0,
                       "too short to fit (" + std::to_string(n) + " common rows)");
    for (std::size_t k = 0; k < n; ++k)
      if (s.time_s[k] != e.time_s[k])
        throw InputError(elbow_path, e.line[k],
                         "time differs from the shoulder log's line " + std::to_string(s.line[k]) +
                             ": the two files are not one test");
    const LogScreening sc[2] = {screen_motor_log(s, models::JointId::shoulder, config),
                                screen_motor_log(e, models::JointId::elbow, config)};
    if (screenings) screenings->insert(screenings->end(), {sc[0], sc[1]});
    // Spans usable on both channels; here an invalid angle is excluded too.
    auto usable = [&](const LogScreening& x) {
      std::vector<std::pair<double, double>> u;
      std::vector<std::pair<double, double>> angle;
      for (const auto& f : x.findings)
        if (!f.excludes_velocity) angle.emplace_back(f.start_s, f.end_s);
      for (auto [a, b] : x.usable) {
        for (const auto& [c, d] : angle) {
          if (d < a || c > b) continue;
          if (c > a) u.emplace_back(a, c);
          a = std::max(a, d);
        }
        if (b > a) u.emplace_back(a, b);
      }
      return u;
    };
    const auto us = usable(sc[0]), ue = usable(sc[1]);
    std::vector<std::pair<double, double>> both;
    for (const auto& [a, b] : us)
      for (const auto& [c, d] : ue)
        if (std::min(b, d) > std::max(a, c)) both.emplace_back(std::max(a, c), std::min(b, d));
    const std::string base = fs::path(shoulder_path).filename().string() + ":" +
                             fs::path(elbow_path).filename().string();
    const bool whole = both.size() == 1 && sc[0].excluded_s == 0 && sc[1].excluded_s == 0 &&
                       sc[0].findings.empty() && sc[1].findings.empty();
    std::size_t kept = 0;
    for (const auto& [a, b] : both) {
      ArmFitRecord r;
      r.shoulder_path = shoulder_path;
      r.elbow_path = elbow_path;
      char buf[64];
      std::snprintf(buf, sizeof buf, "@%g:%g", std::floor(a * 100) / 100, std::ceil(b * 100) / 100);
      r.name = whole ? base : base + buf;
      r.angle_unit = {s.angle_unit, e.angle_unit};
      r.angle_unit_detected = {s.angle_unit_detected, e.angle_unit_detected};
      r.velocity_zero_rad_s = {sc[0].velocity_zero.rad_s, sc[1].velocity_zero.rad_s};
      bool first = true;
      for (std::size_t k = config.skip_first_rows; k < n; ++k) {
        const double t = s.time_s[k] - s.time_s[0];
        if (t < a || t > b) continue;
        if (first) r.theta0_rad = {s.angle_joint_rad[k], e.angle_joint_rad[k]};
        first = false;
        r.time_s.push_back(s.time_s[k]);
        r.current_logged_A.push_back({s.current_A[k], e.current_A[k]});
        r.velocity_motor_rad_s.push_back({s.velocity_motor_rad_s[k] - r.velocity_zero_rad_s[0],
                                          e.velocity_motor_rad_s[k] - r.velocity_zero_rad_s[1]});
      }
      if (r.time_s.size() < 50) continue;
      std::vector<double> c[2];
      for (const auto& i : r.current_logged_A)
        for (int j = 0; j < 2; ++j) c[j].push_back(i[j]);
      const std::vector<double> d0 = current_rate_A_s(r.time_s, c[0]),
                                d1 = current_rate_A_s(r.time_s, c[1]);
      for (std::size_t k = 0; k < d0.size(); ++k) r.current_rate_A_s.push_back({d0[k], d1[k]});
      r.current_A = r.current_logged_A;
      if (check_pairs)
        if (const auto why = swapped_pair(r)) throw InputError(shoulder_path, 0, *why);
      out.push_back(std::move(r));
      ++kept;
    }
    if (kept == 0)
      throw InputError(shoulder_path, 0,
                       "nothing left to fit or score in this pair after the screening; give "
                       "--no-screen to use it anyway, or leave it out");
  }
  return out;
}

void apply_current_monitor(std::vector<ArmFitRecord>& records, const std::array<double, 2>& tau) {
  for (auto& r : records)
    for (std::size_t k = 0; k < r.current_A.size(); ++k)
      for (int j = 0; j < 2; ++j)
        r.current_A[k][j] = models::motor_current_from_monitor(r.current_logged_A[k][j],
                                                               r.current_rate_A_s[k][j], tau[j]);
}

JointPackPrior joint_pack_prior(const nlohmann::json& pack, const std::string& path) {
  JointPackPrior p;
  return reading_pack_file(path, [&] {
    if (pack.contains("current_monitor") && pack["current_monitor"].contains("time_constant_s"))
      p.monitor_tau_s = pack["current_monitor"]["time_constant_s"].get<double>();
    const models::JointMotorParameters jp =
        models::joint_parameters_from_json(models::pack_parameters(pack));
    const auto& m = jp.motor;
    const double J = m.inertia_motor_side_kg_m2;
    p.ratio = {m.torque_constant_Nm_per_A / J, m.friction.viscous_Nm_s_per_rad / J,
               m.friction.coulomb_Nm / J, m.friction.sigma_s_per_rad};
    // The larger of the covariance's and the between-log standard errors (the honest one).
    const char* names[4] = {"k_t", "viscous_motor_side", "coulomb_motor_side", "sigma"};
    for (int i = 0; i < 4; ++i) {
      double se = 0;
      for (const char* block : {"std_error", "std_error_between_logs"})
        if (pack.contains(block) && pack[block].contains(names[i]) &&
            pack[block][names[i]].is_number())
          se = std::max(se, pack[block][names[i]].get<double>());
      p.std_error[i] = i == 3 ? se : se / J;
    }
    return p;
  });
}

models::ArmParameters arm_from_joint_packs(const nlohmann::json& shoulder,
                                           const std::string& shoulder_path,
                                           const nlohmann::json& elbow,
                                           const std::string& elbow_path,
                                           const MotorFitConfig& config) {
  models::ArmParameters p;
  const std::pair<const nlohmann::json*, const std::string*> packs[2] = {
      {&shoulder, &shoulder_path}, {&elbow, &elbow_path}};
  for (int j = 0; j < 2; ++j) {
    const auto& pack = *packs[j].first;
    const std::string& path = *packs[j].second;
    p.joint[j] = reading_pack_file(path, [&] {
      models::read_envelope(pack, models::PackKind::joint_motor);
      return models::joint_parameters_from_json(models::pack_parameters(pack));
    });
    if (p.joint[j].joint != static_cast<models::JointId>(j))
      throw InputError(path, 0,
                       std::string("field 'parameters.joint': this is the ") +
                           models::to_string(p.joint[j].joint) + "'s pack, expected the " +
                           models::to_string(static_cast<models::JointId>(j)) + "'s");
  }
  p.links = config.links;
  return p;
}

namespace {}  // namespace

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

ArmRefitResult refit_arm_map(const models::ArmParameters& start,
                             const std::vector<ArmFitRecord>& fit, const MotorFitConfig& config,
                             const std::array<JointPackPrior, 2>& priors) {
  ArmRefitResult out;
  out.map = true;
  const models::ArmModel<double> base = start.model();
  constexpr int kParams = 9;
  double q[kParams];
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
    auto* cost = new ceres::DynamicAutoDiffCostFunction<ArmMapResidual, kParams>(
        new ArmMapResidual{&rec, base, config.simulation, &weight});
    for (int b = 0; b < kParams; ++b) cost->AddParameterBlock(1);
    cost->SetNumResiduals(static_cast<int>(2 * rec.time_s.size()));
    ids.push_back(problem.AddResidualBlock(cost, nullptr, blocks));
    sizes.push_back(2 * rec.time_s.size());
  }
  // The bench's knowledge of the ratios as a Gaussian prior.
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 4; ++i)
      if (priors[j].std_error[i] > 0) {
        ceres::Matrix A(1, 1);
        A(0, 0) = 1.0 / priors[j].std_error[i];
        ceres::Vector b(1);
        b(0) = priors[j].ratio[i];
        problem.AddResidualBlock(new ceres::NormalPrior(A, b), nullptr, &q[1 + 4 * j + i]);
      }
  // The configured link masses (CAD notes) are known to a factor: a log-normal prior on mu.
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<LogScalePrior, 1, 1>(
                               new LogScalePrior{config.arm_link_mass_scale_prior_log_sd}),
                           nullptr, &q[0]);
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
  apply_bounds(problem, params);
  // The simulation error is far from quadratic in mu (a joint whose torque is too large for the
  // gravity it meets runs away), so the local refit starts from the best point of a grid over mu,
  // the ratios at the bench values.
  {
    double best = INFINITY, best_mu = 1.0;
    ceres::Problem::EvaluateOptions eval;
    eval.residual_blocks = ids;
    for (double g = config.arm_link_mass_scale_lower;
         g <= config.arm_link_mass_scale_upper * 1.0001; g *= 1.1) {
      q[0] = g;
      double cost = 0;
      problem.Evaluate(eval, &cost, nullptr, nullptr, nullptr);
      if (std::isfinite(cost) && cost < best) {
        best = cost;
        best_mu = g;
      }
    }
    q[0] = best_mu;
  }
  ceres::Solver::Summary summary;
  for (int pass = 0; pass < 2; ++pass) {
    weight = residual_weight(problem, ids, sizes, weight);
    solve_arm(problem, summary);
  }
  out.solver_report = summary.BriefReport();
  out.stats = parameter_statistics(problem, params, sizes);
  // Back to the physical form: the joints' J as in their packs, the links' masses and inertias x
  // mu.
  out.after = start;
  for (auto& l : out.after.links.link) {
    l.mass_kg *= q[0];
    l.inertia_com_kg_m2 *= q[0];
  }
  for (int j = 0; j < 2; ++j) {
    auto& jp = out.after.joint[j];
    const double J = base.joints[j].inertia_motor_side_kg_m2;
    const double k_t0 = jp.motor.torque_constant_Nm_per_A;
    jp.motor.torque_constant_Nm_per_A = q[1 + 4 * j] * J;
    jp.motor.friction = {q[2 + 4 * j] * J, q[3 + 4 * j] * J, q[4 + 4 * j]};
    jp.k_f_Nm_per_A *= jp.motor.torque_constant_Nm_per_A / k_t0;
    jp.friction_current = {jp.motor.friction.viscous_Nm_s_per_rad / jp.k_f_Nm_per_A,
                           jp.motor.friction.coulomb_Nm / jp.k_f_Nm_per_A,
                           jp.motor.friction.sigma_s_per_rad};
  }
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

namespace {

nlohmann::json arm_scores_json(const ArmScores& s) {
  nlohmann::json recs = nlohmann::json::array();
  for (const auto& [name, e] : s.records)
    recs.push_back({{"name", name}, {"nmse_shoulder", e[0]}, {"nmse_elbow", e[1]}});
  if (s.records.empty()) return {{"nmse", nullptr}, {"records", recs}};
  return {{"nmse", s.pooled_nmse},
          {"nmse_shoulder", s.joint_nmse[0]},
          {"nmse_elbow", s.joint_nmse[1]},
          {"records", recs}};
}

}  // namespace

nlohmann::json arm_pack(const ArmRefitResult& r, const MotorFitConfig& config,
                        const Provenance& prov, const nlohmann::json& logs) {
  nlohmann::json se = nlohmann::json::object(), ab = nlohmann::json::array();
  estimates_json(r.stats, se, ab);
  nlohmann::json fit = arm_scores_json(r.fit_after);
  fit["nmse_before_refit"] = r.fit_before.pooled_nmse;
  nlohmann::json val = arm_scores_json(r.validation_after);
  if (!r.validation_before.records.empty())
    val["nmse_before_refit"] = r.validation_before.pooled_nmse;
  nlohmann::json notes = {
      r.map ? "full-arm MAP refit: the links' mass scale mu (masses and inertias of both links "
              "x mu; the bench logs identify only the joints' ratios to J, the arm's gravity and "
              "links weigh them against the links) and the ratios k_t/J, b/J, tau_c/J, sigma "
              "under a Gaussian prior from the joint packs (estimate and the larger standard "
              "error), mu under a log-normal prior around the configured links; std_error is the "
              "posterior's"
            : "full-arm refit (thesis 7.4): k_t and b of both joints fixed from the joint packs; "
              "tau_c and sigma refitted by simulation error of the motor-side velocities of both "
              "joints",
      "the currents are rebuilt with each joint pack's current-monitor time constant "
      "(i + tau di/dt)",
      "friction evaluated at the motor speed N dtheta and reflected by N "
      "(docs/reference/model.md#the-two-joint-arm; the "
      "authors' code used the joint speed, erratum 10.1)",
      r.map ? "J of each joint kept from its pack; k_t, b, tau_c from the refitted ratios; k_f "
              "scaled with k_t, so beta and gamma keep their meaning"
            : "k_t is identified relative to J; gamma = tau_c / k_f with k_f kept from the joint "
              "pack",
      r.map ? "link lengths and centres of mass from the configuration "
              "(docs/reference/model.md#reference-values); masses and inertias the "
              "configuration's x the refitted mass scale"
            : "link parameters from the configuration (docs/reference/model.md#reference-values), "
              "not fitted"};
  if (!ab.empty())
    notes.push_back(
        "some parameters sit on a bound (see at_bound): their values are limits, not "
        "estimates");
  for (const auto& [a, b] : r.stats.strongly_correlated)
    notes.push_back(a + " and " + b +
                    " are correlated beyond 0.99: the data determine only a "
                    "combination of them (for tau_c and sigma: the slope tau_c sigma / 2 near zero "
                    "speed, which acts like viscous friction)");
  // What the refit estimated, by the names std_error uses (the links' mass scale and the ratios
  // to J for the MAP refit; tau_c and sigma for the thesis's): the figures its summary prints.
  nlohmann::json estimates = nlohmann::json::object();
  for (const auto& p : r.stats.parameters) estimates[p.name] = p.value;
  return models::seal(
      pack_envelope(prov, models::PackKind::arm),
      {{"parameters", models::to_json(r.after)},
       {"parameters_before_refit", models::to_json(r.before)},
       {"estimates", estimates},
       {"std_error", se},
       {"at_bound", ab},
       {"fit", fit},
       {"validation", val},
       {"current_monitor", {{"time_constant_s", {r.monitor_tau_s[0], r.monitor_tau_s[1]}}}},
       {"procedure",
        {{"refit", r.map ? "map" : "coulomb"},
         {"solver", r.solver_report},
         {"hold", to_string(config.simulation.hold)},
         {"scored_after_driver_filter", config.simulation.driver_filter}}},
       {"logs", logs},
       {"config", config.source},
       {"notes", notes}});
}

std::string arm_refit_summary(const ArmRefitResult& r) {
  std::string out = r.map ? "arm: full-arm MAP refit (the links' mass scale free, the ratios to J "
                            "under the bench packs' prior)\n"
                          : "arm: full-arm refit of tau_c and sigma (thesis 7.4)\n";
  char buf[256];
  for (const auto& p : r.stats.parameters) {
    const std::string leaf = p.name.substr(p.name.rfind('.') + 1);
    const char* unit = leaf == "mass_scale"     ? "–"
                       : leaf == "k_t_over_J"   ? "N m/(A kg m²)"
                       : leaf == "b_over_J"     ? "1/s"
                       : leaf == "tau_c_over_J" ? "rad/s²"
                                                : models::motor_parameter_unit(leaf);
    if (p.std_error)
      std::snprintf(buf, sizeof buf, "  %-28s %10.5g %-6s +- %.3g\n", p.name.c_str(), p.value, unit,
                    *p.std_error);
    else
      std::snprintf(
          buf, sizeof buf, "  %-28s %10.5g %-6s %s\n", p.name.c_str(), p.value, unit,
          p.at_bound.empty() ? "not identifiable" : ("AT " + p.at_bound + " BOUND").c_str());
    out += buf;
  }
  auto line = [&](const char* what, const ArmScores& a, const ArmScores& b) {
    if (a.records.empty()) return;
    std::snprintf(buf, sizeof buf,
                  "  %-10s velocity NMSE before %.4f -> after %.4f (shoulder %.4f -> %.4f, elbow "
                  "%.4f -> %.4f)\n",
                  what, a.pooled_nmse, b.pooled_nmse, a.joint_nmse[0], b.joint_nmse[0],
                  a.joint_nmse[1], b.joint_nmse[1]);
    out += buf;
  };
  for (const auto& [a, b] : r.stats.strongly_correlated)
    out += "  note: " + a + " and " + b +
           " are correlated beyond 0.99 (only a combination is identified)\n";
  line("fit", r.fit_before, r.fit_after);
  line("validation", r.validation_before, r.validation_after);
  return out;
}

}  // namespace axo::ident
