#include "axo/ident/motor/motor_fit_run.hpp"

#include <cmath>
#include <cstdio>
#include <tuple>

#include "axo/ident/io/input_error.hpp"
#include "axo/ident/io/pack_file.hpp"
#include "axo/ident/motor/arm_pack.hpp"
#include "axo/ident/motor/arm_refit.hpp"
#include "axo/ident/motor/joint_identity_check.hpp"
#include "axo/ident/motor/joint_motor_fit.hpp"
#include "axo/ident/motor/log_intake.hpp"

namespace axo::ident {

namespace {

/// The usable logs of `args` (folders expanded, log_intake.hpp); the others go to `skipped`.
std::vector<PreparedLog> prepared_logs(const std::vector<std::string>& args, models::JointId joint,
                                       const MotorFitConfig& config, LogRole role,
                                       std::vector<models::PackInput>& inputs,
                                       std::vector<SkippedLog>& skipped) {
  std::vector<PreparedLog> out;
  for (const auto& a : joint_log_arguments(args)) {
    try {
      out.push_back(prepare_joint_log(a, joint, config, role));
      inputs.push_back(hashed_input(parse_log_selection(a).path));
    } catch (const InputError& e) {
      skipped.push_back(skipped_log(a, role == LogRole::fit ? "fit" : "validation", e));
    }
  }
  return out;
}

/// Skipped logs join the pack's logs[], marked `skipped`.
void add_skipped(nlohmann::json& logs, const std::vector<SkippedLog>& skipped) {
  for (nlohmann::json s : to_json(skipped)) {
    s["skipped"] = true;
    logs.push_back(s);
  }
}

/// Refuses a fit left with no usable fit log, with the table of what was skipped; the error
/// names the first skipped fit log's file and line (the only one, when one log was given).
void require_fit_logs(bool any, const std::vector<SkippedLog>& skipped) {
  if (any) return;
  std::string file;
  long line = 0;
  for (const auto& s : skipped)
    if (s.role == "fit") {
      file = s.file;
      line = s.line;
      break;
    }
  throw InputError(
      file, line,
      "no fit log is usable, so nothing was fitted and no pack written\n" + skipped_table(skipped));
}

nlohmann::json logs_json(const std::vector<PreparedLog>& logs, const char* role) {
  nlohmann::json out = nlohmann::json::array();
  for (const auto& l : logs) {
    nlohmann::json j = to_json(l.screening);
    j["role"] = role;
    nlohmann::json names = nlohmann::json::array();
    for (const auto& r : l.records) names.push_back(r.name);
    j["records"] = names;
    out.push_back(j);
  }
  return out;
}

std::string screening_summary(const std::vector<PreparedLog>& logs) {
  std::string out;
  for (const auto& l : logs) out += screening_text(l.screening);
  return out.empty() ? "" : "screening:\n" + out;
}

}  // namespace

/// Pooled validation NMSE differences below this are ties (docs/results/motor-fits.md).
constexpr double kMethodTieNmse = 0.005;

MotorFitOutcome run_joint_fit(JointFitRequest r) {
  std::vector<SkippedLog> skipped;
  const auto fit_logs =
      prepared_logs(r.fit_logs, r.joint, r.config, LogRole::fit, r.provenance.inputs, skipped);
  require_fit_logs(!fit_logs.empty(), skipped);
  const auto val_logs = prepared_logs(r.validate_logs, r.joint, r.config, LogRole::validation,
                                      r.provenance.inputs, skipped);
  const auto fit = records_of(fit_logs);
  const auto val = records_of(val_logs);
  const JointFitResult two = fit_joint_two_stage(r.joint, fit, val, r.config);
  std::optional<OneStageResult> one;
  if (r.one_stage) one = fit_joint_one_stage(r.joint, fit, val, r.config, &two.params.motor);
  // The pack's method: as asked; by default the one that validates better, or without validation
  // logs the one-stage fit (the model the recovery tests show unbiased;
  // docs/results/motor-fits.md).
  JointFitMethod m = r.one_stage ? JointFitMethod::one_stage : JointFitMethod::two_stage;
  std::string why;
  if (!r.one_stage) {
    why = "the one-stage fit was turned off";
  } else if (r.method) {
    m = *r.method;
    why = "as asked (--method)";
  } else if (!val.empty()) {
    // A difference below kMethodTieNmse is no evidence either way (the validation logs of one
    // joint differ among themselves by more): the one-stage fit, the more reliable, is kept.
    const double d = one->validation.pooled_nmse - two.validation.pooled_nmse;
    const bool one_better = d > -kMethodTieNmse;
    m = one_better ? JointFitMethod::one_stage : JointFitMethod::two_stage;
    char buf[200];
    if (std::abs(d) < kMethodTieNmse)
      std::snprintf(buf, sizeof buf,
                    "both validate alike (pooled NMSE %.4f one-stage, %.4f two-stage: closer than "
                    "%.3f), and the one-stage fit is the more reliable",
                    one->validation.pooled_nmse, two.validation.pooled_nmse, kMethodTieNmse);
    else
      std::snprintf(buf, sizeof buf, "it validates better (pooled NMSE %.4f against %.4f)",
                    one_better ? one->validation.pooled_nmse : two.validation.pooled_nmse,
                    one_better ? two.validation.pooled_nmse : one->validation.pooled_nmse);
    why = buf;
  } else {
    why =
        "no validation logs were given; the one-stage fit is the default (it fits the monitor's "
        "lag "
        "and is unbiased on simulated logs)";
  }
  const models::JointMotor<double>& chosen =
      m == JointFitMethod::one_stage ? one->params.motor : two.params.motor;
  if (r.check_joint)
    if (const auto mismatch = joint_mismatch(r.joint, chosen))
      throw InputError(r.fit_logs.empty() ? "" : parse_log_selection(r.fit_logs[0]).path, 0,
                       *mismatch);
  nlohmann::json logs = logs_json(fit_logs, "fit");
  for (auto& v : logs_json(val_logs, "validation")) logs.push_back(v);
  add_skipped(logs, skipped);
  MotorFitOutcome out;
  out.pack = joint_motor_pack(two, one, m, why, logs, r.config, r.provenance);
  out.summary = screening_summary(fit_logs) + screening_summary(val_logs) +
                joint_fit_summary(two, one) + "pack parameters from the " +
                (m == JointFitMethod::one_stage ? "one" : "two") + "-stage fit: " + why + "\n" +
                skipped_table(skipped);
  return out;
}

MotorFitOutcome run_arm_refit(ArmRefitRequest r) {
  std::vector<LogScreening> fit_screens, val_screens;
  std::vector<SkippedLog> skipped;
  // Each pair on its own: one that cannot be used is skipped, not the end of the refit.
  auto records = [&](const std::vector<std::string>& pairs, std::vector<LogScreening>& screens,
                     const char* role) {
    std::vector<ArmFitRecord> out;
    for (const std::string& pair : arm_pair_arguments(pairs)) {
      try {
        std::vector<LogScreening> sc;
        auto got = load_arm_records({pair}, r.unit, r.config, &sc, r.check_pairs);
        const auto colon = pair.find(':');
        r.provenance.inputs.push_back(hashed_input(pair.substr(0, colon)));
        r.provenance.inputs.push_back(hashed_input(pair.substr(colon + 1)));
        out.insert(out.end(), got.begin(), got.end());
        screens.insert(screens.end(), sc.begin(), sc.end());
      } catch (const InputError& e) {
        skipped.push_back(skipped_log(pair, role, e));
      }
    }
    return out;
  };
  auto fit = records(r.fit_pairs, fit_screens, "fit");
  require_fit_logs(!fit.empty(), skipped);
  auto val = records(r.validate_pairs, val_screens, "validation");
  r.provenance.inputs.push_back(hashed_input(r.shoulder_pack));
  r.provenance.inputs.push_back(hashed_input(r.elbow_pack));
  const nlohmann::json shoulder = read_pack_file(r.shoulder_pack),
                       elbow = read_pack_file(r.elbow_pack);
  const auto start = arm_from_joint_packs(shoulder, r.shoulder_pack, elbow, r.elbow_pack, r.config);
  const std::array<JointPackPrior, 2> priors = {joint_pack_prior(shoulder, r.shoulder_pack),
                                                joint_pack_prior(elbow, r.elbow_pack)};
  for (auto* list : {&fit, &val})
    apply_current_monitor(*list, {priors[0].monitor_tau_s, priors[1].monitor_tau_s});
  const ArmRefitResult result = refit_arm(start, fit, val, r.config, priors);
  nlohmann::json logs = nlohmann::json::array();
  for (const auto& [list, role] : {std::pair{&fit_screens, "fit"}, {&val_screens, "validation"}})
    for (const auto& sc : *list) {
      nlohmann::json j = to_json(sc);
      j["role"] = role;
      logs.push_back(j);
    }
  add_skipped(logs, skipped);
  std::string summary;
  for (const auto* list : {&fit_screens, &val_screens})
    for (const auto& sc : *list) summary += screening_text(sc);
  if (!summary.empty()) summary = "screening:\n" + summary;
  nlohmann::json joint_packs = nlohmann::json::array();
  for (const auto& [joint, path, pack] :
       {std::tuple{"shoulder", &r.shoulder_pack, &shoulder}, {"elbow", &r.elbow_pack, &elbow}})
    joint_packs.push_back(
        {{"joint", joint},
         {"path", *path},
         {"poor", pack->value("quality", nlohmann::json::object()).value("poor", false)}});
  return {arm_pack(result, r.config, r.provenance, logs, joint_packs),
          summary + arm_refit_summary(result) + skipped_table(skipped)};
}

}  // namespace axo::ident
