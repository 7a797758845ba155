#include "axo/ident/motor/motor_fit_run.hpp"

#include "axo/ident/io/pack_file.hpp"
#include "axo/ident/motor/arm_refit.hpp"
#include "axo/ident/motor/joint_motor_fit.hpp"

namespace axo::ident {

namespace {

std::vector<JointFitRecord> joint_records(const std::vector<std::string>& args,
                                          const MotorFitConfig& config,
                                          std::vector<models::PackInput>& inputs) {
  std::vector<JointFitRecord> out;
  for (const auto& a : args) {
    const LogSelection sel = parse_log_selection(a);
    out.push_back(prepare_joint_record(read_motor_log(sel.path, AngleUnitChoice::detect), config,
                                       sel.start_s, sel.end_s));
    inputs.push_back(hashed_input(sel.path));
  }
  return out;
}

}  // namespace

MotorFitOutcome run_joint_fit(JointFitRequest r) {
  const auto fit = joint_records(r.fit_logs, r.config, r.provenance.inputs);
  const auto val = joint_records(r.validate_logs, r.config, r.provenance.inputs);
  const JointFitResult two = fit_joint_two_stage(r.joint, fit, val, r.config);
  std::optional<OneStageResult> one;
  if (r.one_stage) one = fit_joint_one_stage(r.joint, fit, val, r.config, &two.params.motor);
  const JointFitMethod m = r.one_stage ? r.method : JointFitMethod::two_stage;
  MotorFitOutcome out;
  out.pack = joint_motor_pack(two, one, m, r.config, r.provenance);
  out.summary = std::string("pack parameters from the ") +
                (m == JointFitMethod::one_stage ? "one" : "two") + "-stage fit\n" +
                joint_fit_summary(two, one);
  return out;
}

MotorFitOutcome run_arm_refit(ArmRefitRequest r) {
  const auto fit = load_arm_records(r.fit_pairs, r.unit, r.config);
  const auto val = load_arm_records(r.validate_pairs, r.unit, r.config);
  for (const auto* list : {&fit, &val})
    for (const auto& rec : *list) {
      r.provenance.inputs.push_back(hashed_input(rec.shoulder_path));
      r.provenance.inputs.push_back(hashed_input(rec.elbow_path));
    }
  r.provenance.inputs.push_back(hashed_input(r.shoulder_pack));
  r.provenance.inputs.push_back(hashed_input(r.elbow_pack));
  const auto start = arm_from_joint_packs(read_pack_file(r.shoulder_pack), r.shoulder_pack,
                                          read_pack_file(r.elbow_pack), r.elbow_pack, r.config);
  const ArmRefitResult result = refit_arm(start, fit, val, r.config);
  return {arm_pack(result, r.config, r.provenance), arm_refit_summary(result)};
}

}  // namespace axo::ident
