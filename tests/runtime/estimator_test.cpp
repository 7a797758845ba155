// The on-arm torque estimator and its muscle packs: psi on the 100 Hz grid as the golden vector's
// causal mode, torque from psi as the golden Hill vectors, the stale-EMG ramp, refusal of bad
// muscle packs naming the field; and the admittance and torque modes of the controller in closed
// loop on the simulated arm.
#include <gtest/gtest.h>

#include <cmath>

#include "axo/ident/sim/arm_simulation.hpp"
#include "axo/ident/synth/bundled_dataset.hpp"
#include "axo/models/muscle_torque_model.hpp"
#include "axo/models/pack/pack_checksum.hpp"
#include "axo/runtime/computed_torque_controller.hpp"
#include "axo/runtime/muscle_runtime_config.hpp"
#include "axo/runtime/torque_estimator.hpp"
#include "support/allocation_counter.hpp"
#include "support/golden.hpp"

using namespace axo;
using namespace axo::runtime;

namespace {

nlohmann::json muscle(const char* name, int pod) {
  // The thesis's 4-muscle triceps values (docs/reference/model.md#reference-values), admissible
  // poles.
  return {{"name", name},    {"channel", {{"band", 0}, {"pod", pod}}},
          {"C1", -0.62},     {"C2", -0.55},
          {"A", 0.24},       {"d", 0.03},
          {"L_max_mm", 581}, {"L_CE0_mm", 191},
          {"L_ts_mm", 323},  {"F_CEmax", 4293},
          {"xi", 0.95},      {"S_PE", 2.91},
          {"S_SE", 1.61},    {"phi_m", 0.54},
          {"phi_v", 0.75}};
}

nlohmann::json muscle_pack(double rate, nlohmann::json muscles) {
  return models::seal_pack({{"format", "axo-pack"},
                            {"version", 1},
                            {"kind", "muscle"},
                            {"parameters",
                             {{"model", "2-muscle"},
                              {"emg_mode", "causal"},
                              {"emg_rate_hz", rate},
                              {"geometry", "excursion"},
                              {"torque_rate_hz", 100},
                              {"muscles", muscles}}}});
}

std::string refusal(const nlohmann::json& p) {
  try {
    load_muscle_pack(p, "m.json");
  } catch (const PackError& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST(MusclePack, RefusesBadPacksNamingTheField) {
  const nlohmann::json good = muscle_pack(80, {muscle("biceps", 4), muscle("triceps", 8)});
  EXPECT_EQ(load_muscle_pack(good, "m.json")->muscles.size(), 2u);
  nlohmann::json p = good;
  p["parameters"]["emg_mode"] = "thesis";
  EXPECT_EQ(
      refusal(models::seal_pack(p)),
      "m.json: field 'parameters.emg_mode': 'thesis': the runtime runs only 'causal' calibrations");
  p = good;
  p["parameters"]["muscles"][1]["F_CEmax"] = 20000;
  EXPECT_EQ(refusal(models::seal_pack(p)).substr(0, 59),
            "m.json: field 'parameters.muscles[1].F_CEmax': 20000.000000");
  p = good;
  p["parameters"]["muscles"][0]["C1"] = 0.42;  // the thesis's own biceps poles
  p["parameters"]["muscles"][0]["C2"] = -0.87;
  EXPECT_EQ(refusal(models::seal_pack(p)).substr(0, 48),
            "m.json: field 'parameters.muscles[0].C1': C1, C2");
  p = good;
  p["parameters"]["muscles"][0]["L_max_mm"] = 400;  // < L_CE0 + L_ts
  EXPECT_EQ(refusal(models::seal_pack(p)),
            "m.json: field 'parameters.muscles[0].L_max_mm': must exceed L_CE0_mm + L_ts_mm");
  p = good;
  p["parameters"]["emg_rate_hz"] = 50;  // cannot carry a 30 Hz high-pass
  EXPECT_NE(refusal(models::seal_pack(p)).find("'parameters.emg_rate_hz'"), std::string::npos);
  p = good;
  p["parameters"]["muscles"][0]["channel"]["pod"] = 9;
  EXPECT_EQ(refusal(models::seal_pack(p)),
            "m.json: field 'parameters.muscles[0].channel.pod': must be 1..8");
  p = good;
  p["parameters"]["muscles"][0]["phi_v"] = 0.5;  // edited after sealing
  EXPECT_EQ(refusal(p),
            "m.json: field 'checksum': does not match the pack's content (edited or damaged)");
}

TEST(TorqueEstimator, PsiOnTheGridMatchesTheCausalVector) {
  AXO_REQUIRE_SHARED("spec/vectors/emg_chain_grid.csv");
  const auto dir = test::shared_dir() / "spec/vectors";
  const double fs = test::read_json(dir / "emg_chain_params.json")["fs_used_hz"];
  const auto stream = test::read_columns(dir / "emg_chain_stream.csv");
  const auto grid = test::read_columns(dir / "emg_chain_grid.csv");
  TorqueEstimator est(load_muscle_pack(muscle_pack(fs, {muscle("biceps", 1)}), "m"));
  std::size_t next = 0;
  double scale = 0;
  for (double v : grid.at("psi_causal")) scale = std::max(scale, std::abs(v));
  for (std::size_t g = 0; g < grid.at("grid_rel_s").size(); ++g) {
    const double t = grid.at("grid_rel_s")[g];
    while (next < stream.at("t_rel_s").size() && stream.at("t_rel_s")[next] <= t) {
      std::array<int, 8> pods{};
      pods[0] = static_cast<int>(stream.at("emg")[next]);
      est.push_emg(0, stream.at("t_rel_s")[next], pods);
      ++next;
    }
    est.grid_step(t, 90, 0);
    EXPECT_NEAR(est.psi(0), grid.at("psi_causal")[g], 1e-9 * scale) << g;
  }
}

TEST(MuscleTorqueModel, TorqueFromPsiMatchesTheHillVectors) {
  AXO_REQUIRE_SHARED("spec/vectors/muscle2_excursion.csv");
  const auto dir = test::shared_dir() / "spec/vectors";
  const auto params = test::read_json(dir / "muscle2_params.json");
  const auto in = test::read_columns(dir / "muscle2_inputs.csv");
  const auto out = test::read_columns(dir / "muscle2_excursion.csv");
  std::vector<models::MuscleSpec> specs;
  for (const auto& m : params["muscles"])
    specs.push_back({models::parse_muscle(m["name"]),
                     {m["C1"], m["C2"], m["A"], m["d"], m["L_max_mm"], m["L_CE0_mm"], m["L_ts_mm"],
                      m["F_CEmax"], m["xi"], m["S_PE"], m["S_SE"], m["phi_m"], m["phi_v"]}});
  models::MuscleTorqueModel model(specs, models::MuscleGeometry::excursion);
  for (std::size_t k = 0; k < in.at("t_s").size(); ++k) {
    const double tau = model.step({in.at("psi_biceps")[k], in.at("psi_triceps")[k], 0, 0},
                                  in.at("theta_e_deg")[k], in.at("theta_s_deg")[k]);
    EXPECT_TRUE(test::near_rel(tau, out.at("torque_total")[k], 1e-6)) << k;
  }
}

TEST(TorqueEstimator, StaleEmgRampsTheEstimateToZeroAndBack) {
  TorqueEstimator est(load_muscle_pack(muscle_pack(80, {muscle("biceps", 4)}), "m"));
  std::array<int, 8> pods{};
  double t = 0.0, last = 0.0;
  auto run = [&](double until, bool emg) {
    for (; t < until - 1e-12; t += 0.01) {
      if (emg) {
        for (int s = 0; s < 8; ++s) {  // ~80 Hz of a strong contraction
          pods[3] = (s % 2 ? 90 : -90);
          est.push_emg(0, t + s * 0.00125, pods);
        }
      }
      last = est.grid_step(t + 0.01, 90, 0);
    }
  };
  run(2.0, true);
  const double live = est.raw_torque_Nm();
  ASSERT_GT(std::abs(live), 0.1);
  EXPECT_NEAR(last, live, 1e-12);  // fully ramped up after 2 s
  run(2.09, false);                // under 100 ms without EMG: unchanged
  EXPECT_FALSE(est.stale());
  run(2.2, false);
  EXPECT_TRUE(est.stale());
  run(2.45, false);  // 100 ms stale + 200 ms ramp: zero
  EXPECT_EQ(last, 0.0);
  run(2.55, true);  // back: ramping up, not jumping
  EXPECT_GT(std::abs(last), 0.0);
  EXPECT_LT(std::abs(last), std::abs(est.raw_torque_Nm()));
}

TEST(TorqueEstimator, StreamingAllocatesNothing) {
  TorqueEstimator est(
      load_muscle_pack(muscle_pack(80, {muscle("biceps", 4), muscle("triceps", 8)}), "m"));
  std::array<int, 8> pods{};
  const long before = test::allocations();
  for (int k = 0; k < 20000; ++k) {
    pods[3] = (k * 37) % 200 - 100;
    pods[7] = (k * 53) % 200 - 100;
    est.push_emg(0, k * 0.0125, pods);
    if (k % 4 == 0) est.grid_step(k * 0.0125, 60 + 30 * std::sin(k * 0.001), 0);
  }
  EXPECT_EQ(test::allocations() - before, 0);
}

namespace {
ConfigPtr truth_config() {
  return load_arm_pack(
      models::seal_pack({{"format", "axo-pack"},
                         {"version", 1},
                         {"kind", "arm"},
                         {"parameters", models::to_json(ident::reference_truth())}}),
      "truth");
}
}  // namespace

TEST(ControllerModes, AdmittanceMovesTheElbowAtTenOverSPlusTenOfTheHumanTorque) {
  ComputedTorqueController ctl(truth_config());
  const double tau_h = 0.3;  // N m: steady velocity 10/10 x 0.3 = 0.3 rad/s
  const auto traj = ident::simulate_arm_closed_loop(
      ctl.config().arm.model(), 0.0, 0.005, 400, ident::ArmState{{0.5, 0.6}, {0.0, 0.0}},
      [&](double, const ident::ArmState& s) -> std::array<double, 2> {
        ControllerInput in;
        in.mode = ControlMode::admittance;
        in.human_torque_Nm = tau_h;
        in.theta_rad = s.theta_rad;
        in.dtheta_rad_s = s.dtheta_rad_s;
        in.theta_ref_rad = {0.5, 0.0};  // shoulder held
        in.enable = true;
        return ctl.tick(in).current_A;
      });
  // After 2 s (1 - e^-20 of the way): 0.3 rad/s, times 1 + K_p T_c / K_v = 1.03 for the lead
  // theta_d = theta_meas + T_c dtheta_d of thesis 14.5.
  EXPECT_NEAR(traj.state.back().dtheta_rad_s[1], 0.3 * (1 + 108 * 0.005 / 18), 0.002);
  EXPECT_NEAR(traj.state.back().theta_rad[0], 0.5, 0.01);
}

TEST(ControllerModes, TorqueModeAddsTheAmplifiedHumanTorque) {
  // With a perfect model, gravity, friction and coupling are compensated: the elbow accelerates as
  // B theta'' = K_tau tau_h (shoulder held by its own loop), starting from rest.
  ComputedTorqueController ctl(truth_config());
  ControllerInput in;
  in.mode = ControlMode::torque;
  in.human_torque_Nm = 0.5;
  in.theta_rad = {0.5, 0.6};
  in.theta_ref_rad = {0.5, 0.0};
  in.enable = true;
  const ControllerOutput o = ctl.tick(in);
  const auto model = ctl.config().arm.model();
  const models::Vec2<double> a =
      models::arm_acceleration(model, models::Vec2<double>(0.5, 0.6), models::Vec2<double>(0, 0),
                               models::Vec2<double>(o.current_A[0], o.current_A[1]));
  const models::Mat2<double> B = models::arm_inertia_matrix(model, models::Vec2<double>(0.5, 0.6));
  const models::Vec2<double> tau = B * a;  // the net torque the motors leave after compensation
  EXPECT_NEAR(tau(1), 2.0 * 0.5, 1e-9);
  EXPECT_NEAR(tau(0), 0.0, 1e-9);
}

TEST(TorqueEstimator, ANonFiniteAngleDoesNotPoisonTheEstimate) {
  // Found by the soak test: one NaN elbow reading used to enter the Hill state and make every
  // later estimate NaN. Now the last finite angle is held for that step.
  auto make = [] {
    return TorqueEstimator(
        load_muscle_pack(muscle_pack(80, {muscle("biceps", 4), muscle("triceps", 8)}), "m"));
  };
  TorqueEstimator clean = make(), hit = make();
  std::array<int, 8> pods{};
  double a = 0, b = 0;
  for (int k = 0; k < 400; ++k) {
    pods[3] = (k * 37) % 200 - 100;
    pods[7] = (k * 53) % 200 - 100;
    clean.push_emg(0, k * 0.01, pods);
    hit.push_emg(0, k * 0.01, pods);
    const double angle = 70.0;
    a = clean.grid_step(k * 0.01, angle, 0);
    b = hit.grid_step(k * 0.01, k == 200 ? NAN : (k == 201 ? INFINITY : angle), 0);
    ASSERT_TRUE(std::isfinite(b)) << k;
  }
  EXPECT_NEAR(a, b, 1e-12);  // a held angle equal to the true one changes nothing
}
