#include "axo/ident/motor/joint_motor_fit.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <future>

#include "axo/ident/io/input_error.hpp"
#include "axo/ident/motor/current_reconstruction.hpp"
#include "axo/ident/sim/joint_simulation.hpp"
#include "axo/ident/sim/joint_velocity_simulator.hpp"
#include "axo/models/current_monitor.hpp"
#include "axo/models/driver_velocity_filter.hpp"
#include "axo/models/nmse.hpp"
#include "motor/ceres_stop.hpp"
#include "optim/ceres_statistics.hpp"

namespace axo::ident {

namespace {

ceres::Solver::Options solver_options() {
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  o.max_num_iterations = 200;
  o.function_tolerance = 1e-12;
  o.gradient_tolerance = 1e-14;
  o.parameter_tolerance = 1e-12;
  o.logging_type = ceres::SILENT;
  o.num_threads = 1;
  return o;
}

/// Applies the bounds, solves, refuses an unusable solution; returns Ceres' one-line report.
std::string solve_bounded(ceres::Problem& problem, const std::vector<ScalarParameter>& params,
                          const std::string& what) {
  apply_bounds(problem, params);
  ceres::Solver::Summary s;
  ceres::Solver::Options o = solver_options();
  StopOnRequest stop;
  o.callbacks.push_back(&stop);
  throw_if_stop_requested();
  ceres::Solve(o, &problem, &s);
  throw_if_stop_requested();
  if (!s.IsSolutionUsable() || s.termination_type == ceres::FAILURE)
    throw std::runtime_error(what + " failed: " + s.message);
  return s.BriefReport();
}

/// Centred moving average of odd width, shrinking at the ends.
std::vector<double> moving_average(const std::vector<double>& x, int width) {
  const long half = width / 2;
  const long n = static_cast<long>(x.size());
  std::vector<double> y(x.size());
  for (long k = 0; k < n; ++k) {
    const long a = std::max(0L, k - half), b = std::min(n - 1, k + half);
    double s = 0;
    for (long j = a; j <= b; ++j) s += x[j];
    y[k] = s / static_cast<double>(b - a + 1);
  }
  return y;
}

struct SteadyStateResidual {
  double omega, current;
  template <class T>
  bool operator()(const T* beta, const T* gamma, const T* sigma, T* r) const {
    const models::FrictionCurrent<T> f{beta[0], gamma[0], sigma[0]};
    r[0] = T(current) - models::friction_current_A(f, T(omega));
    return true;
  }
};

/// Simulation error of one record for the dynamics (k_t, b, tau_c, sigma) built from the blocks.
struct SimulationResidual {
  const JointFitRecord* rec;
  JointVelocitySimulation sim;
  double J, N;
  // Two-stage: blocks (k_t, k_f), friction current fixed. One-stage: (k_t, b, tau_c, sigma) and,
  // when fit_monitor, the current monitor's time constant as a fifth block.
  bool one_stage;
  models::FrictionCurrent<double> friction;
  bool fit_monitor{false};
  double monitor_tau_s{0.0};  ///< used when not fitted
  /// The current that drives the model when tau is not fitted: rebuilt once, when the residual is
  /// added (add_simulation_residuals), not at every evaluation.
  std::vector<double> current{};

  template <class T>
  bool operator()(T const* const* p, T* r) const {
    models::JointMotor<T> m;
    m.inertia_motor_side_kg_m2 = T(J);
    m.gear_ratio = N;
    m.torque_constant_Nm_per_A = p[0][0];
    if (one_stage) {
      m.friction = {p[1][0], p[2][0], p[3][0]};
    } else {
      const models::FrictionCurrent<T> f{T(friction.beta_A_s_per_rad), T(friction.gamma_A),
                                         T(friction.sigma_s_per_rad)};
      m.friction = models::scale_friction(f, p[1][0]);
    }
    const std::size_t n = rec->time_s.size();
    std::vector<T> w(n);
    if (one_stage && fit_monitor) {
      std::vector<T> i(n);
      for (std::size_t k = 0; k < n; ++k)
        i[k] = models::motor_current_from_monitor(T(rec->current_A[k]), T(rec->current_rate_A_s[k]),
                                                  p[4][0]);
      simulate_joint_velocity(m, rec->time_s.data(), i.data(), n, T(rec->velocity_rad_s[0]), sim,
                              w.data());
    } else {
      simulate_joint_velocity(m, rec->time_s.data(), current.data(), n, T(rec->velocity_rad_s[0]),
                              sim, w.data());
    }
    for (std::size_t k = 0; k < n; ++k) r[k] = w[k] - T(rec->velocity_rad_s[k]);
    return true;
  }
};

void add_simulation_residuals(ceres::Problem& problem, const std::vector<JointFitRecord>& records,
                              const SimulationResidual& proto, const std::vector<double*>& blocks) {
  for (const auto& rec : records) {
    if (rec.current_rate_A_s.size() != rec.current_A.size())
      throw std::invalid_argument("record '" + rec.name +
                                  "': current_rate_A_s missing (current_reconstruction.hpp)");
    SimulationResidual f = proto;
    f.rec = &rec;
    if (!(f.one_stage && f.fit_monitor)) f.current = rec.motor_current(f.monitor_tau_s);
    auto* cost =
        new ceres::DynamicAutoDiffCostFunction<SimulationResidual, 5>(new SimulationResidual(f));
    for (std::size_t b = 0; b < blocks.size(); ++b) cost->AddParameterBlock(1);
    cost->SetNumResiduals(static_cast<int>(rec.time_s.size()));
    problem.AddResidualBlock(cost, nullptr, blocks);
  }
}

std::vector<std::size_t> sizes(const std::vector<JointFitRecord>& records) {
  std::vector<std::size_t> s;
  for (const auto& r : records) s.push_back(r.time_s.size());
  return s;
}

}  // namespace

SteadyStateFit fit_steady_state_friction(const std::vector<JointFitRecord>& records,
                                         const MotorFitConfig& config) {
  SteadyStateFit out;
  std::vector<double> omega, current;
  std::vector<std::size_t> record_sizes;
  const double tau = models::driver_velocity_filter_time_constant_s();
  const long half_window = config.steady_window_points / 2;
  for (const auto& rec : records) {
    const std::size_t n = rec.velocity_rad_s.size();
    std::vector<double> w = moving_average(rec.velocity_rad_s, config.smoothing_points);
    auto derivative = [&](const std::vector<double>& x) {
      std::vector<double> d(n, 0.0);
      for (std::size_t k = 1; k + 1 < n; ++k)
        d[k] = (x[k + 1] - x[k - 1]) / (rec.time_s[k + 1] - rec.time_s[k - 1]);
      return d;
    };
    if (config.steady_undo_driver_filter) {
      // The logged velocity y is the driver's 5 Hz first-order filter of the motor speed w:
      // w = y + tau dy/dt. Steady state is about w, not y.
      const std::vector<double> dy = derivative(w);
      for (std::size_t k = 0; k < n; ++k) w[k] += tau * dy[k];
      w = moving_average(w, config.smoothing_points);
    }
    const std::vector<double> a = derivative(w);
    std::vector<char> quiet(n, 0);
    for (std::size_t k = 1; k + 1 < n; ++k)
      quiet[k] = std::abs(a[k]) < config.zero_acceleration_threshold_rad_s2;
    std::size_t kept = 0;
    for (long k = 1; k + 1 < static_cast<long>(n); ++k) {
      ++out.total_samples;
      bool steady = true;
      for (long j = std::max(1L, k - half_window);
           j <= std::min<long>(n - 2, k + half_window) && steady; ++j)
        steady = quiet[j];
      if (steady) {
        omega.push_back(w[k]);
        current.push_back(rec.current_A[k]);
        ++kept;
      }
    }
    record_sizes.push_back(kept);
  }
  out.samples = omega.size();
  if (out.samples < 10)
    throw std::runtime_error("steady-state friction: only " + std::to_string(out.samples) +
                             " near-zero-acceleration samples (threshold " +
                             std::to_string(config.zero_acceleration_threshold_rad_s2) +
                             " rad/s^2); raise steady_state.zero_acceleration_threshold_rad_s2");
  double beta = config.beta.initial, gamma = config.gamma.initial, sigma = config.sigma.initial;
  ceres::Problem problem;
  for (std::size_t k = 0; k < omega.size(); ++k)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<SteadyStateResidual, 1, 1, 1, 1>(
                                 new SteadyStateResidual{omega[k], current[k]}),
                             nullptr, &beta, &gamma, &sigma);
  const std::vector<ScalarParameter> params{
      {"beta", &beta, config.beta.lower, config.beta.upper},
      {"gamma", &gamma, config.gamma.lower, config.gamma.upper},
      {"sigma", &sigma, config.sigma.lower, config.sigma.upper}};
  solve_bounded(problem, params, "steady-state friction fit");
  out.friction = {beta, gamma, sigma};
  out.stats = parameter_statistics(problem, params, record_sizes);
  return out;
}

Scores score_joint(const models::JointMotor<double>& motor,
                   const std::vector<JointFitRecord>& records, const JointVelocitySimulation& sim,
                   double monitor_tau_s) {
  Scores s;
  std::vector<std::vector<double>> modelled;
  std::vector<std::span<const double>> meas_spans, model_spans;
  JointSimulationOptions opt;
  opt.hold = sim.hold;
  // Scoring accuracy: 1e-6 rad/s is far below the 0.614 rad/s ADC step of the measurement.
  opt.integrator.relative_tolerance = 1e-7;
  opt.integrator.absolute_tolerance = 1e-6;
  modelled.resize(records.size());
  std::vector<std::future<void>> jobs;
  for (std::size_t r = 0; r < records.size(); ++r)
    jobs.push_back(std::async(std::launch::async, [&, r] {
      const auto& rec = records[r];
      const JointTrajectory tr = simulate_joint(motor, rec.time_s, rec.motor_current(monitor_tau_s),
                                                rec.velocity_rad_s[0], 0.0, opt);
      modelled[r] = sim.driver_filter ? tr.omega_filtered_rad_s : tr.omega_motor_rad_s;
    }));
  for (auto& f : jobs) f.get();
  for (std::size_t r = 0; r < records.size(); ++r) {
    const auto& m = records[r].velocity_rad_s;
    const auto& h = modelled[r];
    double se = 0;
    for (std::size_t k = 0; k < m.size(); ++k) se += (m[k] - h[k]) * (m[k] - h[k]);
    s.records.push_back({records[r].name, models::nmse_fitness(m, h),
                         std::sqrt(se / static_cast<double>(m.size())), m.size()});
    meas_spans.emplace_back(m);
    model_spans.emplace_back(h);
  }
  if (!records.empty()) s.pooled_nmse = models::nmse_fitness_pooled(meas_spans, model_spans);
  return s;
}

JointFitResult fit_joint_two_stage(models::JointId joint, const std::vector<JointFitRecord>& fit,
                                   const std::vector<JointFitRecord>& validation,
                                   const MotorFitConfig& config) {
  if (fit.empty()) throw std::invalid_argument("fit_joint_two_stage: no fit records");
  const int j = static_cast<int>(joint);
  JointFitResult out;
  out.joint = joint;
  out.steady = fit_steady_state_friction(fit, config);

  double k_t = config.k_t.initial, k_f = config.k_f.initial;
  ceres::Problem problem;
  SimulationResidual proto{
      nullptr, config.simulation,  config.inertia_motor_side[j], config.gear_ratio[j],
      false,   out.steady.friction};
  add_simulation_residuals(problem, fit, proto, {&k_t, &k_f});
  const std::vector<ScalarParameter> params{{"k_t", &k_t, config.k_t.lower, config.k_t.upper},
                                            {"k_f", &k_f, config.k_f.lower, config.k_f.upper}};
  out.solver_report = solve_bounded(problem, params, "dynamic fit (k_t, k_f)");
  out.dynamic = parameter_statistics(problem, params, sizes(fit));

  out.params.joint = joint;
  out.params.k_f_Nm_per_A = k_f;
  out.params.friction_current = out.steady.friction;
  out.params.motor.inertia_motor_side_kg_m2 = config.inertia_motor_side[j];
  out.params.motor.gear_ratio = config.gear_ratio[j];
  out.params.motor.torque_constant_Nm_per_A = k_t;
  out.params.motor.friction = models::scale_friction(out.steady.friction, k_f);
  out.fit = score_joint(out.params.motor, fit, config.simulation);
  out.validation = score_joint(out.params.motor, validation, config.simulation);
  return out;
}

namespace {

/// The one-stage problem on `records` from `start`; returns the solved values and statistics.
FitStatistics solve_one_stage(const std::vector<JointFitRecord>& records, int j,
                              const MotorFitConfig& config, double (&v)[5], std::string* report) {
  double& k_t = v[0];
  double& b = v[1];
  double& tau_c = v[2];
  double& sigma = v[3];
  double& tau_m = v[4];
  ceres::Problem problem;
  SimulationResidual proto{
      nullptr, config.simulation, config.inertia_motor_side[j], config.gear_ratio[j], true, {}};
  proto.fit_monitor = config.fit_current_monitor;
  proto.monitor_tau_s = config.monitor_time_constant.initial;
  std::vector<double*> blocks{&k_t, &b, &tau_c, &sigma};
  if (config.fit_current_monitor) blocks.push_back(&tau_m);
  add_simulation_residuals(problem, records, proto, blocks);
  std::vector<ScalarParameter> params{
      {"k_t", &k_t, config.os_k_t.lower, config.os_k_t.upper},
      {"viscous_motor_side", &b, config.os_viscous.lower, config.os_viscous.upper},
      {"coulomb_motor_side", &tau_c, config.os_coulomb.lower, config.os_coulomb.upper},
      {"sigma", &sigma, config.os_sigma.lower, config.os_sigma.upper}};
  if (config.fit_current_monitor)
    params.push_back({"current_monitor_time_constant", &tau_m, config.monitor_time_constant.lower,
                      config.monitor_time_constant.upper});
  const std::string brief = solve_bounded(problem, params, "one-stage fit (k_t, b, tau_c, sigma)");
  if (report) *report = brief;
  return parameter_statistics(problem, params, sizes(records));
}

}  // namespace

namespace {

/// Between-log spread: the same fit on each log alone (all the usable spans the screening left
/// of it), from the pooled estimate `v`. Its standard error of the mean captures what differs
/// from log to log, which the covariance cannot. Needs three logs or more.
void between_log_errors(const std::vector<JointFitRecord>& fit, int j, const MotorFitConfig& config,
                        const double* v, FitStatistics& stats) {
  std::vector<std::vector<JointFitRecord>> logs;
  for (const auto& rec : fit) {
    auto it = std::find_if(logs.begin(), logs.end(),
                           [&](const auto& g) { return g.front().path == rec.path; });
    if (it == logs.end())
      logs.push_back({rec});
    else
      it->push_back(rec);
  }
  if (logs.size() < 3) return;
  std::vector<std::array<double, 5>> per_log(logs.size());
  std::vector<std::future<void>> jobs;
  for (std::size_t r = 0; r < logs.size(); ++r)
    jobs.push_back(std::async(std::launch::async, [&, r] {
      double w[5] = {v[0], v[1], v[2], v[3], v[4]};
      solve_one_stage(logs[r], j, config, w, nullptr);
      per_log[r] = {w[0], w[1], w[2], w[3], w[4]};
    }));
  for (auto& f : jobs) f.get();
  const int n_par = static_cast<int>(stats.parameters.size());
  for (int p = 0; p < n_par; ++p) {
    double mean = 0, var = 0;
    for (const auto& e : per_log) mean += e[p];
    mean /= static_cast<double>(per_log.size());
    for (const auto& e : per_log) var += (e[p] - mean) * (e[p] - mean);
    var /= static_cast<double>(per_log.size() - 1);
    stats.parameters[p].between_logs_std_error =
        std::sqrt(var / static_cast<double>(per_log.size()));
  }
}

}  // namespace

OneStageResult fit_joint_one_stage(models::JointId joint, const std::vector<JointFitRecord>& fit,
                                   const std::vector<JointFitRecord>& validation,
                                   const MotorFitConfig& config,
                                   const models::JointMotor<double>* start) {
  if (fit.empty()) throw std::invalid_argument("fit_joint_one_stage: no fit records");
  const int j = static_cast<int>(joint);
  auto inside = [](double x, const Bounded3& b) { return std::clamp(x, b.lower, b.upper); };
  double v[5] = {config.os_k_t.initial, config.os_viscous.initial, config.os_coulomb.initial,
                 config.os_sigma.initial, config.monitor_time_constant.initial};
  if (start) {
    v[0] = inside(start->torque_constant_Nm_per_A, config.os_k_t);
    v[1] = inside(start->friction.viscous_Nm_s_per_rad, config.os_viscous);
    v[2] = inside(start->friction.coulomb_Nm, config.os_coulomb);
    v[3] = inside(start->friction.sigma_s_per_rad, config.os_sigma);
  }
  OneStageResult out;
  // Two starts, the given one and the configuration's: a collapsed two-stage result (a steady-state
  // step misled by a contact) would otherwise hold the fit in its valley. The lower cost wins.
  {
    double w[5] = {config.os_k_t.initial, config.os_viscous.initial, config.os_coulomb.initial,
                   config.os_sigma.initial, config.monitor_time_constant.initial};
    std::string report_v, report_w;
    FitStatistics sv = solve_one_stage(fit, j, config, v, &report_v);
    if (start) {
      FitStatistics sw = solve_one_stage(fit, j, config, w, &report_w);
      if (sw.rss < sv.rss) {
        std::copy(std::begin(w), std::end(w), std::begin(v));
        sv = std::move(sw);
        report_v = report_w + " (from the configured start; the two-stage start ended higher)";
      }
    }
    out.stats = std::move(sv);
    out.solver_report = report_v;
  }
  out.monitor_tau_s = v[4];
  between_log_errors(fit, j, config, v, out.stats);
  models::JointMotor<double> m;
  m.inertia_motor_side_kg_m2 = config.inertia_motor_side[j];
  m.gear_ratio = config.gear_ratio[j];
  m.torque_constant_Nm_per_A = v[0];
  m.friction = {v[1], v[2], v[3]};
  out.params = models::joint_parameters_from_dynamics(joint, m, v[0]);
  out.fit = score_joint(m, fit, config.simulation, out.monitor_tau_s);
  out.validation = score_joint(m, validation, config.simulation, out.monitor_tau_s);
  return out;
}

}  // namespace axo::ident
