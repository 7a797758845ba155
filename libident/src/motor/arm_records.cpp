#include "axo/ident/motor/arm_records.hpp"

#include <ceres/ceres.h>
#include <ceres/normal_prior.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "axo/ident/base/residual_correlation.hpp"
#include "axo/ident/io/input_error.hpp"
#include "axo/ident/io/pack_file.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/ident/motor/arm_refit.hpp"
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

namespace {

/// The two logs of a pair, read and checked to be one test of two connected channels.
std::pair<MotorLog, MotorLog> read_pair(const std::string& shoulder_path,
                                        const std::string& elbow_path, AngleUnitChoice unit,
                                        const MotorFitConfig& config) {
  MotorLog s = read_motor_log(shoulder_path, unit);
  MotorLog e = read_motor_log(elbow_path, unit);
  for (const MotorLog* l : {&s, &e})
    if (looks_unconnected(*l))
      throw InputError(l->path, 0,
                       "this channel looks unconnected (angle still while the velocity floats)");
  const std::size_t n = std::min(s.size(), e.size());
  if (n < config.skip_first_rows + 50)
    throw InputError(shoulder_path, 0, "too short to fit (" + std::to_string(n) + " common rows)");
  for (std::size_t k = 0; k < n; ++k)
    if (s.time_s[k] != e.time_s[k])
      throw InputError(elbow_path, e.line[k],
                       "time differs from the shoulder log's line " + std::to_string(s.line[k]) +
                           ": the two files are not one test");
  return {std::move(s), std::move(e)};
}

/// A channel's usable spans with its invalid-angle spans cut out too.
std::vector<std::pair<double, double>> usable_with_angle(const LogScreening& x) {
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
}

/// The spans usable on both channels.
std::vector<std::pair<double, double>> usable_on_both(const LogScreening sc[2]) {
  const auto us = usable_with_angle(sc[0]), ue = usable_with_angle(sc[1]);
  std::vector<std::pair<double, double>> both;
  for (const auto& [a, b] : us)
    for (const auto& [c, d] : ue)
      if (std::min(b, d) > std::max(a, c)) both.emplace_back(std::max(a, c), std::min(b, d));
  return both;
}

/// The record of the span [a, b] s of a pair (rows after the skipped start, velocities less each
/// log's own zero, the logged currents and their rates).
ArmFitRecord span_record(const MotorLog& s, const MotorLog& e, const LogScreening sc[2], double a,
                         double b, const MotorFitConfig& config, const std::string& name) {
  ArmFitRecord r;
  r.shoulder_path = s.path;
  r.elbow_path = e.path;
  r.name = name;
  r.angle_unit = {s.angle_unit, e.angle_unit};
  r.angle_unit_detected = {s.angle_unit_detected, e.angle_unit_detected};
  r.velocity_zero_rad_s = {sc[0].velocity_zero.rad_s, sc[1].velocity_zero.rad_s};
  const std::size_t n = std::min(s.size(), e.size());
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
  if (r.time_s.size() < 50) return r;
  std::vector<double> c[2];
  for (const auto& i : r.current_logged_A)
    for (int j = 0; j < 2; ++j) c[j].push_back(i[j]);
  const std::vector<double> d0 = current_rate_A_s(r.time_s, c[0]),
                            d1 = current_rate_A_s(r.time_s, c[1]);
  for (std::size_t k = 0; k < d0.size(); ++k) r.current_rate_A_s.push_back({d0[k], d1[k]});
  r.current_A = r.current_logged_A;
  return r;
}

}  // namespace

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
    const auto [s, e] = read_pair(shoulder_path, elbow_path, unit, config);
    const LogScreening sc[2] = {screen_motor_log(s, models::JointId::shoulder, config),
                                screen_motor_log(e, models::JointId::elbow, config)};
    if (screenings) screenings->insert(screenings->end(), {sc[0], sc[1]});
    const std::vector<std::pair<double, double>> both = usable_on_both(sc);
    const std::string base = fs::path(shoulder_path).filename().string() + ":" +
                             fs::path(elbow_path).filename().string();
    const bool whole = both.size() == 1 && sc[0].excluded_s == 0 && sc[1].excluded_s == 0 &&
                       sc[0].findings.empty() && sc[1].findings.empty();
    std::size_t kept = 0;
    for (const auto& [a, b] : both) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "@%g:%g", std::floor(a * 100) / 100, std::ceil(b * 100) / 100);
      ArmFitRecord r = span_record(s, e, sc, a, b, config, whole ? base : base + buf);
      if (r.time_s.size() < 50) continue;
      r.shoulder_path = shoulder_path;
      r.elbow_path = elbow_path;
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

}  // namespace axo::ident
