#include "axo/ident/motor/arm_pack.hpp"

#include <ceres/ceres.h>
#include <ceres/normal_prior.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "axo/ident/base/pack_quality.hpp"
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
                        const Provenance& prov, const nlohmann::json& logs,
                        const nlohmann::json& joint_packs) {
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
      with_quality(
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
           {"joint_packs", joint_packs},
           {"notes", notes}},
          models::PackKind::arm));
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
