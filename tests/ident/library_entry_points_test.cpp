// What the commands used to do themselves and now ask the library for: each
// entry point on its own, against the bundled dataset or a closed form.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "axo/ident/io/file_summary.hpp"
#include "axo/ident/io/input_error.hpp"
#include "axo/ident/io/pack_file.hpp"
#include "axo/ident/io/provenance.hpp"
#include "axo/ident/muscle/muscle_calibration_run.hpp"
#include "axo/ident/synth/bundled_dataset.hpp"
#include "axo/ident/synth/synthetic_lab.hpp"
#include "axo/ident/validate/pack_validation.hpp"
#include "support/golden.hpp"
#include "support/process.hpp"

using namespace axo::ident;

namespace {
const std::string kData = (axo::test::source_dir() / "datasets/synthetic").string();

std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(accepted)";
}
}  // namespace

TEST(LibraryEntryPoints, TheRecordedCommandLeavesOutOneOptionAndItsValue) {
  const char* argv[] = {"axo-fit-muscle", "--threads", "4",       "--seed=1",
                        "--threads=2",    "--out",     "a b.json"};
  EXPECT_EQ(command_line_without(7, argv, "--threads"), "axo-fit-muscle --seed=1 --out 'a b.json'");
  EXPECT_EQ(command_line_without(7, argv, "--nothing"), command_line(7, argv));
}

TEST(LibraryEntryPoints, CalibrationSettingsAreTheMethodsDefaultsWithTheUsersOverrides) {
  // The tuned defaults are configs/fit-muscle.json's `search` block, read here from the file
  // itself: what the tool runs is what the configuration says, for both models.
  std::ifstream in((axo::test::source_dir() / "configs/fit-muscle.json").string());
  ASSERT_TRUE(in) << "configs/fit-muscle.json not readable";
  const nlohmann::json file = nlohmann::json::parse(in);
  for (const char* model : {"2-muscle", "4-muscle"}) {
    SCOPED_TRACE(model);
    const nlohmann::json& want = file.at("search").at(model);
    const CalibrationRunSettings d = calibration_settings("cmaes-lm", model, {});
    EXPECT_EQ(d.method, "cmaes-lm");
    EXPECT_EQ(d.starts, 1);
    const nlohmann::json& c = want.at("cmaes");
    EXPECT_EQ(d.cmaes.population, c.at("population").get<int>());
    EXPECT_EQ(d.cmaes.initial_step, c.at("initial_step").get<double>());
    EXPECT_EQ(d.cmaes.diagonal, c.at("diagonal").get<bool>());
    EXPECT_EQ(d.cmaes.early_projection, c.at("early_projection").get<bool>());
    EXPECT_EQ(d.cmaes.max_evaluations, c.at("max_evaluations").get<long>());
    EXPECT_EQ(d.cmaes.run_evaluations, c.at("run_evaluations").get<long>());
    EXPECT_EQ(d.cmaes.early_fit_samples, c.at("early_fit_samples").get<std::size_t>());
    EXPECT_EQ(d.cmaes.early_min_record_samples,
              c.at("early_min_record_samples").get<std::size_t>());
    EXPECT_EQ(d.pso.generations, want.at("pso").at("generations").get<int>());
    EXPECT_EQ(d.polish_iterations, want.at("polish").at("iterations").get<int>());
    EXPECT_EQ(d.polish_screen_iterations, want.at("polish").at("screen_iterations").get<int>());
    EXPECT_EQ(d.polish_recombination, want.at("polish").at("recombination").get<bool>());
  }
  // A user's --config changes the search the tool runs (and so the checkpoint's identity).
  axo::test::TempDir dir;
  const std::string patch =
      dir.write("search.json", R"({"search": {"2-muscle": {"cmaes": {"population": 12}}}})");
  EXPECT_EQ(load_muscle_fit_config("2-muscle", patch).search.cmaes.population, 12);
  EXPECT_EQ(load_muscle_fit_config("4-muscle", patch).search.cmaes.population,
            file.at("search").at("4-muscle").at("cmaes").at("population").get<int>());
  const std::string wrong =
      dir.write("wrong.json", R"({"search": {"2-muscle": {"cmaes": {"populaton": 12}}}})");
  EXPECT_THROW(load_muscle_fit_config("2-muscle", wrong), InputError);
  const std::string zero =
      dir.write("zero.json", R"({"search": {"2-muscle": {"cmaes": {"run_evaluations": 0}}}})");
  EXPECT_NE(refusal([&] {
              load_muscle_fit_config("2-muscle", zero);
            }).find("search.2-muscle.cmaes.run_evaluations"),
            std::string::npos);
  EXPECT_EQ(calibration_settings("pso", "2-muscle", {}).starts, 200);
  CalibrationOverrides o;
  o.starts = 3;
  o.evaluations = 700;
  o.particles = 3;  // narrower than PaGMO's ring of 4: the ring shrinks to fit
  o.seed = 9;
  const CalibrationRunSettings s = calibration_settings("pso-lm", "2-muscle", o);
  EXPECT_EQ(s.starts, 3);
  EXPECT_EQ(s.cmaes.max_evaluations, 700);
  EXPECT_EQ(s.evaluations, 700);
  EXPECT_EQ(s.pso.particles, 3);
  EXPECT_EQ(s.pso.neighbours, 2);
  EXPECT_EQ(s.seed, 9u);
  EXPECT_EQ(refusal([] { calibration_settings("bfgs", "2-muscle", {}); }),
            "optimizer 'bfgs': expected cmaes-lm, pso-lm, pso or nlopt");
  EXPECT_EQ(refusal([] { calibration_settings("pso", "3-muscle", {}); }),
            "model '3-muscle': expected 2-muscle or 4-muscle");
}

TEST(LibraryEntryPoints, EveryKindOfFileIsToldFromItsFirstLine) {
  const std::pair<std::string, std::string> cases[] = {
      {"/elbow/motor1_rs_60_0.1.log", "rad/s, current"},
      {"/elbow/input_rs_60_0.1.log", "channel 1 enabled in"},
      {"/wearer/flexion-1_kincom.txt", "Kin-Com flexion"},
      {"/wearer/flexion-1_emg0.csv", "Myo EMG"},
      {"/wearer/flexion-1_imu1.csv", "Myo IMU"},
      {"/wearer/session.json", "session of subject S-SYN, 4 exercises, 2 band(s)"},
      {"/wearer/truth.pack.json", "muscle pack from axo-simulate"},
      {"/truth.pack.json", "arm pack from axo-simulate"}};
  for (const auto& [file, says] : cases)
    EXPECT_NE(summarize_file(kData + file).find(says), std::string::npos)
        << file << ": " << summarize_file(kData + file);
}

TEST(LibraryEntryPoints, APackIsScoredOnTheDataOfItsKindOrRefusedNamingBoth) {
  ValidationData motor_only;
  motor_only.motor_logs = {kData + "/elbow/motor1_rs_60_0.15.log"};
  const std::string muscle = kData + "/wearer/truth.pack.json";
  EXPECT_NE(refusal([&] { validate_pack(muscle, read_pack_file(muscle), motor_only); })
                .find("field 'kind': a 'muscle' pack does not fit motor logs (expected "
                      "'joint-motor')"),
            std::string::npos);
  ValidationData sessions;
  sessions.sessions = {kData + "/wearer/session.json"};
  const PackValidation v = validate_pack(muscle, read_pack_file(muscle), sessions);
  EXPECT_EQ(v.kind, axo::models::PackKind::muscle);
  EXPECT_EQ(v.records.size(), 2u);  // the two validation exercises
}

TEST(LibraryEntryPoints, ASimulationRunsOnTheReferenceValuesOrAPacksJoints) {
  const SimulationTruth r = simulation_truth("");
  EXPECT_EQ(r.source, kReferenceValuesSource);
  EXPECT_EQ(r.params.joint[1].motor.torque_constant_Nm_per_A,
            reference_truth().joint[1].motor.torque_constant_Nm_per_A);
  const SimulationTruth a = simulation_truth(kData + "/truth.pack.json");
  EXPECT_EQ(a.sha256, file_sha256(kData + "/truth.pack.json"));
  EXPECT_NE(refusal([&] {
              simulation_truth(kData + "/wearer/truth.pack.json");
            }).find("axo-simulate needs an arm or joint-motor pack, not 'muscle'"),
            std::string::npos);
  EXPECT_EQ(default_bench_offset_A(axo::models::JointId::elbow), 0.4);
  EXPECT_EQ(default_bench_offset_A(axo::models::JointId::shoulder), 1.0);
}
