#include "axo/ident/motor/motor_pack.hpp"

#include <cmath>
#include <cstdio>

#include "axo/ident/base/pack_quality.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/models/pack/motor_parameter_table.hpp"
#include "axo/models/pack/pack_envelope.hpp"
#include "axo/models/reference_values.hpp"

namespace axo::ident {

namespace {

std::string fmt(const char* f, double a, double b = 0, double c = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, f, a, b, c);
  return buf;
}

const ParameterEstimate* find(const FitStatistics& st, const std::string& name) {
  for (const auto& p : st.parameters)
    if (p.name == name) return &p;
  return nullptr;
}

/// One parameter line; the name padded to `width` so every line of a block keeps its columns.
std::string pm(const ParameterEstimate& p, int width) {
  char buf[280];
  // The unit of the parameter from the one table (motor_parameter_table.hpp), after the value.
  const std::string name = p.name.substr(p.name.rfind('.') + 1);
  const char* unit = models::motor_parameter_unit(name);
  if (p.std_error && p.between_logs_std_error)
    std::snprintf(buf, sizeof buf,
                  "  %-*s %12.6g %-9s +- %.3g (%.2f %%), between logs +- %.3g (%.2f %%)", width,
                  p.name.c_str(), p.value, unit, *p.std_error,
                  100.0 * *p.std_error / std::abs(p.value), *p.between_logs_std_error,
                  100.0 * *p.between_logs_std_error / std::abs(p.value));
  else if (p.std_error)
    std::snprintf(buf, sizeof buf, "  %-*s %12.6g %-9s +- %.3g (%.2f %%)", width, p.name.c_str(),
                  p.value, unit, *p.std_error, 100.0 * *p.std_error / std::abs(p.value));
  else if (!p.at_bound.empty())
    std::snprintf(buf, sizeof buf, "  %-*s %12.6g %-9s AT %s BOUND (%g): no error bar", width,
                  p.name.c_str(), p.value, unit, p.at_bound == "lower" ? "LOWER" : "UPPER",
                  p.at_bound == "lower" ? p.lower : p.upper);
  else
    std::snprintf(buf, sizeof buf, "  %-*s %12.6g %-9s not identifiable (singular covariance)",
                  width, p.name.c_str(), p.value, unit);
  return buf;
}

std::string score_table(const char* title, const Scores& s) {
  if (s.records.empty()) return "";
  std::string out = std::string("  ") + title + " NMSE (velocity):\n";
  int width = 28;  // as wide as the longest record name (real logs carry folders and windows)
  for (const auto& r : s.records) width = std::max(width, static_cast<int>(r.name.size()));
  char buf[512];
  for (const auto& r : s.records) {
    std::snprintf(buf, sizeof buf, "    %-*s %7.4f   rms %.3f rad/s  (%zu samples)\n", width,
                  r.name.c_str(), r.nmse, r.rms_rad_s, r.samples);
    out += buf;
  }
  std::snprintf(buf, sizeof buf, "    %-*s %7.4f\n", width, "pooled", s.pooled_nmse);
  return out + buf;
}

}  // namespace

nlohmann::json scores_json(const Scores& s) {
  nlohmann::json recs = nlohmann::json::array();
  for (const auto& r : s.records)
    recs.push_back(
        {{"name", r.name}, {"nmse", r.nmse}, {"rms_rad_s", r.rms_rad_s}, {"samples", r.samples}});
  return {{"nmse", s.records.empty() ? nlohmann::json(nullptr) : nlohmann::json(s.pooled_nmse)},
          {"records", recs}};
}

void estimates_json(const FitStatistics& st, nlohmann::json& std_error, nlohmann::json& at_bound) {
  for (const auto& p : st.parameters) {
    std_error[p.name] = p.std_error ? nlohmann::json(*p.std_error) : nlohmann::json(nullptr);
    if (!p.at_bound.empty())
      at_bound.push_back({{"name", p.name},
                          {"bound", p.at_bound},
                          {"value", p.at_bound == "lower" ? p.lower : p.upper}});
  }
}

namespace {

/// The pack block of one method: parameters, errors, bound flags and scores.
nlohmann::json method_block(const models::JointMotorParameters& params, const FitStatistics& stats,
                            const Scores& fit, const Scores& validation) {
  nlohmann::json se = nlohmann::json::object(), ab = nlohmann::json::array(),
                 between = nlohmann::json::object();
  estimates_json(stats, se, ab);
  for (const auto& p : stats.parameters)
    if (p.between_logs_std_error) between[p.name] = *p.between_logs_std_error;
  nlohmann::json b = {{"parameters", models::to_json(params)},
                      {"std_error", se},
                      {"at_bound", ab},
                      {"fit", scores_json(fit)},
                      {"validation", scores_json(validation)},
                      {"std_error_inflation", stats.variance_inflation},
                      {"residual_lag1_autocorrelation", stats.lag1_autocorrelation}};
  if (!between.empty()) b["std_error_between_logs"] = between;
  return b;
}

}  // namespace

nlohmann::json joint_motor_pack(const JointFitResult& r, const std::optional<OneStageResult>& os,
                                JointFitMethod method, const std::string& why,
                                const nlohmann::json& logs, const MotorFitConfig& config,
                                const Provenance& prov) {
  if (method == JointFitMethod::one_stage && !os)
    throw std::invalid_argument("joint_motor_pack: one-stage method without a one-stage result");
  // The two-stage block: its b and tau_c errors combine the two stages (first order, the stages'
  // estimates treated as independent).
  FitStatistics two_stats = r.steady.stats;
  two_stats.parameters.insert(two_stats.parameters.end(), r.dynamic.parameters.begin(),
                              r.dynamic.parameters.end());
  two_stats.variance_inflation = r.dynamic.variance_inflation;
  two_stats.lag1_autocorrelation = r.dynamic.lag1_autocorrelation;
  nlohmann::json two = method_block(r.params, two_stats, r.fit, r.validation);
  auto combined = [&](const char* stage1) -> nlohmann::json {
    const auto* a = find(r.steady.stats, stage1);
    const auto* kf = find(r.dynamic, "k_f");
    if (!a || !kf || !a->std_error || !kf->std_error) return nullptr;
    return std::hypot(kf->value * *a->std_error, a->value * *kf->std_error);
  };
  two["std_error"]["viscous_motor_side"] = combined("beta");
  two["std_error"]["coulomb_motor_side"] = combined("gamma");
  two["steady_state"] = {{"samples", r.steady.samples},
                         {"candidates", r.steady.total_samples},
                         {"rms_A", r.steady.stats.residual_std}};
  two["solver"] = r.solver_report;

  const bool chose_one = method == JointFitMethod::one_stage;
  const nlohmann::json& chosen_block = chose_one ? nlohmann::json() : two;
  nlohmann::json one;
  if (os) {
    one = method_block(os->params, os->stats, os->fit, os->validation);
    one["solver"] = os->solver_report;
  }
  const nlohmann::json& c = chose_one ? one : chosen_block;
  const models::JointMotorParameters& params = chose_one ? os->params : r.params;
  const auto& m = params.motor;
  const double J = m.inertia_motor_side_kg_m2;

  auto ratio = [&](double v, const nlohmann::json& se) {
    return nlohmann::json{{"value", v / J},
                          {"std_error", se.is_null() ? se : nlohmann::json(se.get<double>() / J)}};
  };
  const nlohmann::json& se = c["std_error"];
  nlohmann::json identifiable = {
      {"k_t_over_J", ratio(m.torque_constant_Nm_per_A, se.value("k_t", nlohmann::json()))},
      {"b_over_J",
       ratio(m.friction.viscous_Nm_s_per_rad, se.value("viscous_motor_side", nlohmann::json()))},
      {"tau_c_over_J",
       ratio(m.friction.coulomb_Nm, se.value("coulomb_motor_side", nlohmann::json()))},
      {"sigma",
       {{"value", m.friction.sigma_s_per_rad},
        {"std_error", se.value("sigma", nlohmann::json())}}}};

  const double datasheet = models::reference::datasheet_torque_constant(r.joint);
  nlohmann::json notes = {
      fmt("k_t and k_f are identified relative to J = %.4g kg m^2 (an input, not fitted): only "
          "k_t/J, b/J, tau_c/J and sigma are identifiable from velocity data",
          J),
      "k_f, beta, gamma are not separately identifiable: (k_f, beta, gamma) -> (c k_f, beta/c, "
      "gamma/c) changes nothing; the two-stage procedure pins them by its steady-state step, the "
      "one-stage fit by k_f = k_t",
      fmt("k_t = %.4g N m/A is %.0f %% of the datasheet value %.3g N m/A",
          m.torque_constant_Nm_per_A, 100.0 * m.torque_constant_Nm_per_A / datasheet, datasheet),
      "std_error: covariance scaled by the residual variance and inflated for the residuals' "
      "lag-1 autocorrelation; std_error_between_logs (one-stage): spread of per-log refits, which "
      "also carries what differs between logs; the larger is the honest figure",
  };
  if (!c["at_bound"].empty())
    notes.push_back(
        "some parameters sit on a bound (see at_bound): their values are limits, not estimates");
  notes.push_back(
      chose_one && config.fit_current_monitor
          ? fmt("the model is driven by the motor current rebuilt from the logged (monitor) "
                "current, i + tau di/dt, with the monitor's time constant tau = %.3g s fitted "
                "(current_monitor)",
                os->monitor_tau_s)
          : fmt("the model is driven by the logged current as it is (current monitor time "
                "constant %.3g s)",
                chose_one ? os->monitor_tau_s : 0.0));
  notes.push_back(
      "each log's velocity zero (what its channel reads at rest) is estimated from the log and "
      "recorded with its screening in logs[]");
  const FitStatistics& chosen_stats = chose_one ? os->stats : r.dynamic;
  for (const auto& [a, b] : chosen_stats.strongly_correlated)
    notes.push_back(a + " and " + b +
                    " are correlated beyond 0.99: the data determine only a combination of them");

  // The current monitor's time constant the chosen parameters were fitted with (the two-stage fit
  // drives the model with the logged current as the thesis did: 0).
  nlohmann::json monitor = {{"time_constant_s", chose_one ? os->monitor_tau_s : 0.0},
                            {"fitted", chose_one && config.fit_current_monitor}};
  if (chose_one && config.fit_current_monitor) {
    monitor["std_error"] = c["std_error"].value("current_monitor_time_constant", nlohmann::json());
    for (const auto& b : c["at_bound"])
      if (b["name"] == "current_monitor_time_constant")
        notes.push_back(
            "the current monitor's time constant sits at its " + b["bound"].get<std::string>() +
            " bound: at the lower bound (0) the data show no monitor lag (the logged current is "
            "the motor's own, as in a simulated lab whose lag is in the motor)");
  }
  nlohmann::json pack = {
      {"method", chose_one ? "one-stage" : "two-stage"},
      {"method_reason", why},
      {"current_monitor", monitor},
      {"logs", logs},
      {"parameters", models::to_json(params)},
      {"std_error", c["std_error"]},
      {"at_bound", c["at_bound"]},
      {"identifiable", identifiable},
      {"fit", c["fit"]},
      {"validation", c["validation"]},
      {"two_stage", two},
      {"procedure",
       {{"hold", to_string(config.simulation.hold)},
        {"integrator", config.simulation.integrator == FitIntegrator::rk4 ? "rk4" : "euler"},
        {"substeps", config.simulation.substeps},
        {"scored_after_driver_filter", config.simulation.driver_filter},
        {"velocity_zero_offset_rad_s", config.velocity_zero_offset_rad_s},
        {"velocity_zero_estimated", config.estimate_velocity_zero},
        {"screened", config.screening.enabled}}},
      {"config", config.source},
      {"notes", notes}};
  if (c.contains("std_error_between_logs"))
    pack["std_error_between_logs"] = c["std_error_between_logs"];
  if (os) {
    pack["one_stage"] = one;
    if (!r.validation.records.empty())
      pack["comparison"] = {
          {"two_stage_validation_nmse", r.validation.pooled_nmse},
          {"one_stage_validation_nmse", os->validation.pooled_nmse},
          {"one_stage_beats_two_stage", os->validation.pooled_nmse > r.validation.pooled_nmse}};
  }
  return models::seal(pack_envelope(prov, models::PackKind::joint_motor),
                      with_quality(pack, models::PackKind::joint_motor));
}

std::string joint_fit_summary(const JointFitResult& r, const std::optional<OneStageResult>& os) {
  std::string out = std::string(models::to_string(r.joint)) + ": two-stage fit (thesis ch. 6)\n";
  out += fmt("  steady state: %.0f of %.0f samples near zero acceleration, rms %.4f A\n",
             static_cast<double>(r.steady.samples), static_cast<double>(r.steady.total_samples),
             r.steady.stats.residual_std);
  // One name width for every parameter line of the summary.
  int width = 20;
  for (const auto* st : {&r.steady.stats, &r.dynamic})
    for (const auto& p : st->parameters) width = std::max(width, static_cast<int>(p.name.size()));
  if (os)
    for (const auto& p : os->stats.parameters)
      width = std::max(width, static_cast<int>(p.name.size()));
  for (const auto& p : r.steady.stats.parameters) out += pm(p, width) + "\n";
  for (const auto& p : r.dynamic.parameters) out += pm(p, width) + "\n";
  const auto& m = r.params.motor;
  out += fmt("  => b = %.4g N m s/rad, tau_c = %.4g N m (motor side), J = %.4g kg m^2 (given)\n",
             m.friction.viscous_Nm_s_per_rad, m.friction.coulomb_Nm, m.inertia_motor_side_kg_m2);
  out += score_table("fit", r.fit);
  out += score_table("validation", r.validation);
  if (os) {
    out += "one-stage fit (k_t, b, tau_c, sigma by simulation error; k_f pinned to k_t)\n";
    for (const auto& p : os->stats.parameters) out += pm(p, width) + "\n";
    out += score_table("fit", os->fit);
    out += score_table("validation", os->validation);
    if (!os->validation.records.empty() && !r.validation.records.empty()) {
      const bool better = os->validation.pooled_nmse > r.validation.pooled_nmse;
      out += fmt("  validation NMSE: one-stage %.4f vs two-stage %.4f", os->validation.pooled_nmse,
                 r.validation.pooled_nmse) +
             (better ? ": the one-stage fit is better\n" : ": the two-stage fit is better\n");
    }
  }
  return out;
}

}  // namespace axo::ident
