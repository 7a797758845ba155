#include "axo/ident/motor/arm_refit.hpp"

#include <ceres/ceres.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "axo/ident/io/input_error.hpp"
#include "axo/ident/io/pack_file.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/ident/sim/arm_simulation.hpp"
#include "axo/ident/sim/arm_velocity_simulator.hpp"
#include "axo/models/driver_velocity_filter.hpp"
#include "axo/models/nmse.hpp"
#include "axo/models/pack/motor_parameter_table.hpp"
#include "axo/models/pack/pack_envelope.hpp"
#include "motor/ceres_statistics.hpp"
#include "motor/ceres_stop.hpp"

namespace axo::ident {

namespace fs = std::filesystem;

std::vector<ArmFitRecord> load_arm_records(const std::vector<std::string>& pairs,
                                           AngleUnitChoice unit, const MotorFitConfig& config) {
  std::vector<ArmFitRecord> out;
  for (const auto& pair : pairs) {
    const auto colon = pair.find(':');
    if (colon == std::string::npos || colon == 0 || colon + 1 == pair.size())
      throw std::invalid_argument("'" + pair + "': expected SHOULDER_LOG:ELBOW_LOG");
    ArmFitRecord r;
    r.shoulder_path = pair.substr(0, colon);
    r.elbow_path = pair.substr(colon + 1);
    const MotorLog s = read_motor_log(r.shoulder_path, unit);
    const MotorLog e = read_motor_log(r.elbow_path, unit);
    for (const MotorLog* l : {&s, &e})
      if (looks_unconnected(*l))
        throw InputError(l->path, 0,
                         "this channel looks unconnected (angle still while the velocity floats)");
    const std::size_t n = std::min(s.size(), e.size());
    if (n < config.skip_first_rows + 50)
      throw InputError(r.shoulder_path, 0,
                       "too short to fit (" + std::to_string(n) + " common rows)");
    for (std::size_t k = 0; k < n; ++k)
      if (s.time_s[k] != e.time_s[k])
        throw InputError(r.elbow_path, e.line[k],
                         "time differs from the shoulder log's line " + std::to_string(s.line[k]) +
                             ": the two files are not one test");
    r.name = fs::path(r.shoulder_path).filename().string() + ":" +
             fs::path(r.elbow_path).filename().string();
    r.angle_unit = {s.angle_unit, e.angle_unit};
    r.angle_unit_detected = {s.angle_unit_detected, e.angle_unit_detected};
    const std::size_t k0 = config.skip_first_rows;
    r.theta0_rad = {s.angle_joint_rad[k0], e.angle_joint_rad[k0]};
    for (std::size_t k = k0; k < n; ++k) {
      r.time_s.push_back(s.time_s[k]);
      r.current_A.push_back({s.current_A[k], e.current_A[k]});
      r.velocity_motor_rad_s.push_back(
          {s.velocity_motor_rad_s[k] - config.velocity_zero_offset_rad_s,
           e.velocity_motor_rad_s[k] - config.velocity_zero_offset_rad_s});
    }
    out.push_back(std::move(r));
  }
  return out;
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
    const std::size_t n = rec->time_s.size();
    std::vector<std::array<T, 2>> w(n);
    const std::array<double, 2> dq0{rec->velocity_motor_rad_s[0][0] / base.joints[0].gear_ratio,
                                    rec->velocity_motor_rad_s[0][1] / base.joints[1].gear_ratio};
    simulate_arm_velocity(a, rec->time_s.data(), rec->current_A.data(), n, rec->theta0_rad, dq0,
                          sim, w.data());
    for (std::size_t k = 0; k < n; ++k)
      for (int j = 0; j < 2; ++j) r[2 * k + j] = w[k][j] - T(rec->velocity_motor_rad_s[k][j]);
    return true;
  }
};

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

ArmRefitResult refit_arm(const models::ArmParameters& start, const std::vector<ArmFitRecord>& fit,
                         const std::vector<ArmFitRecord>& validation,
                         const MotorFitConfig& config) {
  if (fit.empty()) throw std::invalid_argument("refit_arm: no fit records");
  ArmRefitResult out;
  out.before = start;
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
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::DENSE_QR;
  o.max_num_iterations = 100;
  o.function_tolerance = 1e-10;
  o.logging_type = ceres::SILENT;
  StopOnRequest stop;
  o.callbacks.push_back(&stop);
  ceres::Solver::Summary summary;
  throw_if_stop_requested();
  ceres::Solve(o, &problem, &summary);
  throw_if_stop_requested();
  if (!summary.IsSolutionUsable()) throw std::runtime_error("arm refit failed: " + summary.message);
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
                        const Provenance& prov) {
  nlohmann::json se = nlohmann::json::object(), ab = nlohmann::json::array();
  estimates_json(r.stats, se, ab);
  nlohmann::json fit = arm_scores_json(r.fit_after);
  fit["nmse_before_refit"] = r.fit_before.pooled_nmse;
  nlohmann::json val = arm_scores_json(r.validation_after);
  if (!r.validation_before.records.empty())
    val["nmse_before_refit"] = r.validation_before.pooled_nmse;
  nlohmann::json notes = {
      "full-arm refit (thesis 7.4): k_t and b of both joints fixed from the joint packs; tau_c and "
      "sigma refitted by simulation error of the motor-side velocities of both joints",
      "friction evaluated at the motor speed N dtheta and reflected by N "
      "(docs/reference/model.md#the-two-joint-arm; the "
      "authors' code used the joint speed, erratum 10.1)",
      "k_t is identified relative to J; gamma = tau_c / k_f with k_f kept from the joint pack",
      "link parameters from the configuration (docs/reference/model.md#reference-values), not "
      "fitted"};
  if (!ab.empty())
    notes.push_back(
        "some parameters sit on a bound (see at_bound): their values are limits, not "
        "estimates");
  for (const auto& [a, b] : r.stats.strongly_correlated)
    notes.push_back(a + " and " + b +
                    " are correlated beyond 0.99: the data determine only a "
                    "combination of them (for tau_c and sigma: the slope tau_c sigma / 2 near zero "
                    "speed, which acts like viscous friction)");
  return models::seal(pack_envelope(prov, models::PackKind::arm),
                      {{"parameters", models::to_json(r.after)},
                       {"parameters_before_refit", models::to_json(r.before)},
                       {"std_error", se},
                       {"at_bound", ab},
                       {"fit", fit},
                       {"validation", val},
                       {"procedure",
                        {{"solver", r.solver_report},
                         {"hold", to_string(config.simulation.hold)},
                         {"scored_after_driver_filter", config.simulation.driver_filter}}},
                       {"config", config.source},
                       {"notes", notes}});
}

std::string arm_refit_summary(const ArmRefitResult& r) {
  std::string out = "arm: full-arm refit of tau_c and sigma (thesis 7.4)\n";
  char buf[256];
  for (const auto& p : r.stats.parameters) {
    const char* unit = models::motor_parameter_unit(p.name.substr(p.name.rfind('.') + 1));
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
