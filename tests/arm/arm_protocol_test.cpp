// The arm's link protocols and files (libmodels axo::arm), against
// docs/reference/formats.md#controller-logs and #the-escon-logger-board-link and closed forms: the
// ESCON board's commands and measurement blocks, the ADC conversions, the link configuration, the
// e3 reference link, the lossless controller log, the trajectory file.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>

#include "axo/arm/arm_link_config.hpp"
#include "axo/arm/arm_log_format.hpp"
#include "axo/arm/e3_protocol.hpp"
#include "axo/arm/escon_link.hpp"
#include "axo/arm/escon_protocol.hpp"
#include "axo/arm/trajectory_check.hpp"
#include "axo/arm/trajectory_file.hpp"
#include "axo/runtime/safety_limits.hpp"
#include "support/process.hpp"

using namespace axo::arm;

namespace {

std::vector<EsconStreamParser::Event> feed(EsconStreamParser& p, const std::string& bytes) {
  std::vector<EsconStreamParser::Event> out;
  for (char c : bytes) {
    auto e = p.feed(c);
    if (e.kind != EsconStreamParser::Event::Kind::none) out.push_back(e);
  }
  return out;
}

}  // namespace

TEST(EsconProtocol, CommandsAreADollarAndTenDigitsWithTheEnableFields) {
  // The example of the formats reference, read by its fields <on1><dir1><pwm1><on2><dir2><pwm2>:
  // channel 1 enabled, dir 1, PWM 46; channel 2 disabled, dir 1, PWM 25.
  EsconCommand ex;
  ex.on = {1, 0};
  ex.dir = {1, 1};
  ex.pwm = {46, 25};
  EXPECT_EQ(encode_escon_command(ex), "$1104601025");
  const auto c = decode_escon_command("$1104601025");
  ASSERT_TRUE(c);
  EXPECT_EQ(*c, ex);
  EXPECT_EQ(encode_escon_command(kEsconDisable), "$0000000000");
  EXPECT_FALSE(decode_escon_command("$110460102"));    // 9 digits
  EXPECT_FALSE(decode_escon_command("$11046010250"));  // 11 digits
  EXPECT_FALSE(decode_escon_command("$2104601025"));   // on 2
  EXPECT_FALSE(decode_escon_command("$1204601025"));   // direction 2
  EXPECT_FALSE(decode_escon_command("$1126001025"));   // PWM 260
  EXPECT_FALSE(decode_escon_command("#1104601025"));
  EsconCommand bad = kEsconDisable;
  bad.on[1] = 2;
  EXPECT_THROW(encode_escon_command(bad), std::invalid_argument);
  bad = kEsconDisable;
  bad.pwm[0] = 256;
  EXPECT_THROW(encode_escon_command(bad), std::invalid_argument);
  EXPECT_EQ(escon_default_baud(EsconFirmware::late_2016), 115200);
  EXPECT_EQ(escon_command_length(EsconFirmware::late_2016), 11u);
}

TEST(EsconProtocol, TheEarlyFirmwareTakesEightDigitsAndADisabledChannelAsPwmZero) {
  EsconCommand c;
  c.on = {1, 0};
  c.dir = {1, 1};
  c.pwm = {46, 200};
  EXPECT_EQ(encode_escon_command(c, EsconFirmware::early_2016), "$10461000");
  const auto d = decode_escon_command("$10460025", EsconFirmware::early_2016);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->on, (std::array<int, 2>{1, 1}));  // no enable field: always enabled
  EXPECT_EQ(d->pwm[1], 25);
  EXPECT_FALSE(decode_escon_command("$1104601025", EsconFirmware::early_2016));
  EXPECT_EQ(escon_default_baud(EsconFirmware::early_2016), 9600);
  EXPECT_EQ(parse_escon_firmware("early-2016"), EsconFirmware::early_2016);
  EXPECT_EQ(parse_escon_firmware("late-2016"), EsconFirmware::late_2016);
  EXPECT_FALSE(parse_escon_firmware("2017"));
}

TEST(EsconProtocol, TheFirmwareReadsAnyTenCharactersThroughAtoi) {
  // As C's atoi reads each fixed-width field, and as the pins take the values: a well-formed
  // command reads as itself.
  EXPECT_EQ(parse_command_as_firmware("1104601025"), *decode_escon_command("$1104601025"));
  // A letter ends a field's digits ("4x6" -> 4); a field with no digit reads 0 (driver off).
  EsconCommand c = parse_command_as_firmware("x14x601025");
  EXPECT_EQ(c.on[0], 0);
  EXPECT_EQ(c.dir[0], 1);
  EXPECT_EQ(c.pwm[0], 4);
  // Any non-zero digit drives an enable or direction pin high; PWM 999 keeps its low 8 bits
  // (999 & 255 = 231), 255 is fully on, a leading blank and a sign are read by atoi.
  c = parse_command_as_firmware("9999920 -5");
  EXPECT_EQ(c.on, (std::array<int, 2>{1, 1}));
  EXPECT_EQ(c.dir, (std::array<int, 2>{1, 0}));
  EXPECT_EQ(c.pwm[0], 999 & 255);
  EXPECT_EQ(c.pwm[1], (-5) & 255);
  EXPECT_EQ(parse_command_as_firmware("1125511255").pwm, (std::array<int, 2>{255, 255}));
  // A short command reads as if padded with NULs: the missing fields are 0.
  EXPECT_EQ(parse_command_as_firmware("11046"), (EsconCommand{{1, 0}, {1, 0}, {46, 0}}));
  // The early firmware's 8 characters: no enable field.
  EXPECT_EQ(parse_command_as_firmware("10460025", EsconFirmware::early_2016),
            (EsconCommand{{1, 1}, {1, 0}, {46, 25}}));
}

TEST(EsconProtocol, TextBeforeTheFirstSampleIsSkippedAndAfterItAFault) {
  EsconStreamParser p;
  auto ev = feed(p, "\xf0\x01\r\nScheduler running\r\n");
  ASSERT_EQ(ev.size(), 2u);
  EXPECT_EQ(ev[0].kind, EsconStreamParser::Event::Kind::text);
  EXPECT_EQ(ev[0].error, "line 1: '\\xf0\\x01'");
  EXPECT_EQ(ev[1].error, "line 2: 'Scheduler running'");
  EXPECT_FALSE(p.synchronised());
  ev = feed(p, encode_escon_block({1, 10, 300, 509, 512}) + encode_escon_block({2, 10, 1, 2, 3}));
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, EsconStreamParser::Event::Kind::sample);
  EXPECT_TRUE(p.synchronised());
  ev = feed(p, "Scheduler running\r\n");  // the board restarted mid-run
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, EsconStreamParser::Event::Kind::error);
  EXPECT_EQ(ev[0].error,
            "line 7: expected '$' or ',<channel>,<time>,<angle>,<velocity>,<current>'");
}

TEST(EsconProtocol, AdcCountsConvertAsTheLabsLogsWere) {
  // docs/reference/formats.md#the-escon-logger-board-link: angle = 204.0 - 0.296 k deg, velocity =
  // (k - 511.5) x 0.6141814 rad/s, current = (k - 512) x 0.005865 A; the logs' rest velocity -1.535
  // rad/s is ADC 509.
  EXPECT_DOUBLE_EQ(escon_angle_deg(0), 204.0);
  EXPECT_NEAR(escon_angle_deg(1023), 204.0 - 302.808, 1e-12);
  EXPECT_NEAR(escon_velocity_rad_s(509), -1.5354535, 1e-9);
  EXPECT_DOUBLE_EQ(escon_current_A(512), 0.0);
  EXPECT_NEAR(escon_current_A(600), 88 * 0.005865, 1e-12);
  for (int k : {0, 1, 100, 509, 511, 512, 777, 1023}) {
    EXPECT_EQ(escon_angle_counts(escon_angle_deg(k)), k);
    EXPECT_EQ(escon_velocity_counts(escon_velocity_rad_s(k)), k);
    EXPECT_EQ(escon_current_counts(escon_current_A(k)), k);
  }
  EXPECT_EQ(escon_current_counts(100.0), 1023);  // clipped to the ADC
  EXPECT_EQ(escon_angle_counts(1000.0), 0);
}

TEST(EsconProtocol, BlocksAssembleIntoSamplesAndBadLinesAreNamed) {
  EsconStreamParser p;
  const std::string two =
      encode_escon_block({1, 2496, 300, 509, 512}) + encode_escon_block({2, 2496, 400, 520, 600});
  auto ev = feed(p, two);
  ASSERT_EQ(ev.size(), 1u);
  ASSERT_EQ(ev[0].kind, EsconStreamParser::Event::Kind::sample);
  EXPECT_EQ(ev[0].sample.time_ms, 2496);
  EXPECT_EQ(ev[0].sample.channel[0].angle, 300);
  EXPECT_EQ(ev[0].sample.channel[1].current, 600);
  // LF only and blanks are fine.
  ev = feed(p, "$\n , 1 ,2506,300,509,512\n$\n,2,2506,400,520,600\n\n");
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_EQ(ev[0].kind, EsconStreamParser::Event::Kind::sample);
  // Each damage class, with its line number (this parser has read 9 lines so far: 4, then 4 and a
  // blank).
  struct Case {
    std::string bytes, error;
  };
  const std::vector<Case> cases{
      {"garbage\r\n", "line 10: expected '$' or ',<channel>,<time>,<angle>,<velocity>,<current>'"},
      {",1,10,1,2,3\r\n", "line 11: measurement block without its '$' line"},
      {"$\r\n$\r\n", "line 13: '$' twice without a measurement block"},
      {"$\r\n,3,10,1,2,3\r\n", "line 15: channel 3 (expected 1 or 2)"},
      {"$\r\n,1,10,1,2,1024\r\n", "line 17: ADC count 1024 outside 0..1023"},
      {"$\r\n,1,10,1,2\r\n", "line 19: expected 5 integer fields after ','"},
      {"$\r\n,1,10,1,2,x\r\n", "line 21: expected 5 integer fields after ','"},
      {"$\r\n,2,10,1,2,3\r\n", "line 23: channel 2 block at 10 ms without channel 1"},
      {"$\r\n,1,10,1,2,3\r\n$\r\n,2,20,1,2,3\r\n",
       "line 27: channel 2 time 20 ms differs from channel 1's 10 ms"},
      {"$\r\n,1,10,1,2,3\r\n$\r\n,1,20,1,2,3\r\n",
       "line 31: sample at 10 ms has no channel 2 block"},
  };
  for (const auto& c : cases) {
    ev = feed(p, c.bytes);
    ASSERT_EQ(ev.size(), 1u) << c.bytes;
    EXPECT_EQ(ev[0].kind, EsconStreamParser::Event::Kind::error);
    EXPECT_EQ(ev[0].error, c.error);
  }
  ev = feed(p, std::string(200, 'x'));
  ASSERT_EQ(ev.size(), 1u);
  EXPECT_NE(ev[0].error.find("longer than any measurement line"), std::string::npos);
}

TEST(LinkConfig, DefaultsMatchTheThesisTwoJointLogs) {
  const ArmLinkConfig c = arm_link_config_from_json(default_arm_link_json(), "defaults");
  EXPECT_EQ(c.joint[0].channel, 2);  // shoulder
  EXPECT_EQ(c.joint[1].channel, 1);  // elbow
  EXPECT_DOUBLE_EQ(c.joint[0].current_gain_A, 3.0);
  EXPECT_DOUBLE_EQ(c.joint[1].current_gain_A, 1.0);
  EXPECT_EQ(c.firmware, EsconFirmware::late_2016);
  // +-G (pwm - 25) / 205 A in whole steps toward zero: the elbow (channel 1) at +0.5 A is
  // 102.5 steps -> PWM 25 + 102 = 127, dir 1; both drivers enabled.
  EsconCommand cmd = encode_currents(c, {0.0, 0.5});
  EXPECT_EQ(encode_escon_command(cmd), "$1112710000");
  cmd = encode_currents(c, {-1.5, 0.0});  // shoulder on channel 2, negative: dir 0
  EXPECT_EQ(cmd.dir[1], 0);
  EXPECT_EQ(cmd.pwm[1], 25 + 102);
  const auto back = decode_currents(c, cmd);
  EXPECT_LE(std::abs(back[0]), 1.5);  // never more than asked, by less than a step
  EXPECT_NEAR(back[0], -1.5, 3.0 / 205 + 1e-12);
  EXPECT_EQ(back[1], 0.0);
  // Below one step: zero (PWM 0, under the set-value band); above the band's top: clamped.
  EXPECT_EQ(encode_escon_command(encode_currents(c, {0.001, -0.001})), "$1000010000");
  EXPECT_EQ(encode_currents(c, {100.0, 0}).pwm[1], 230);
  EXPECT_EQ(encode_escon_command(encode_currents(c, {NAN, NAN})), "$1000010000");
  // A joint not enabled: its driver's on digit 0, PWM 0, whatever current was asked.
  EXPECT_EQ(encode_escon_command(encode_currents(c, {1.0, 0.5}, {true, false})), "$0000011093");
  EXPECT_EQ(decode_currents(c, encode_currents(c, {1.0, 0.5}, {false, false})),
            (std::array<double, 2>{0.0, 0.0}));
  // A disabled driver makes no current whatever its PWM.
  EXPECT_EQ(decode_currents(c, EsconCommand{{0, 0}, {1, 1}, {200, 200}}),
            (std::array<double, 2>{0.0, 0.0}));
  // Counts to SI with the joint's wiring: the velocity is motor side over the gear.
  const JointReading r = convert_counts(c.joint[1], {1, 0, 338, 520, 600}, 50.0);
  EXPECT_NEAR(r.theta_rad, (204.0 - 0.296 * 338) * M_PI / 180, 1e-12);
  EXPECT_NEAR(r.dtheta_rad_s, 8.5 * 0.6141814 / 50.0, 1e-12);
  EXPECT_NEAR(r.current_A, 88 * 0.005865, 1e-12);
}

TEST(LinkConfig, EncodingCountsIsTheInverseOfReadingThem) {
  // A wiring with every sign flipped and offsets: what the simulated board encodes reads back as
  // the true values within half an ADC step of each channel.
  JointWiring w;
  w.channel = 2;
  w.angle_sign = -1;
  w.angle_offset_deg = 170.0;
  w.velocity_sign = -1;
  w.velocity_offset_rad_s = -1.535;
  w.current_sign = -1;
  for (const auto& [theta, omega, current] :
       {std::array<double, 3>{0.3, 12.0, 0.4}, std::array<double, 3>{1.2, -30.0, -0.7},
        std::array<double, 3>{0.0, 0.0, 0.0}}) {
    const EsconChannelCounts c = encode_counts(w, 1234, theta, omega, current);
    EXPECT_EQ(c.channel, 2);
    EXPECT_EQ(c.time_ms, 1234);
    const JointReading r = convert_counts(w, c, 50.0);
    EXPECT_NEAR(r.theta_rad, theta, 0.5 * 0.296 * M_PI / 180 + 1e-12);
    EXPECT_NEAR(r.dtheta_rad_s * 50.0, omega, 0.5 * 0.6141814 + 1e-12);
    EXPECT_NEAR(r.current_A, current, 0.5 * 0.005865 + 1e-12);
  }
}

TEST(LinkConfig, PatchesMergeAndBadValuesAreRefusedNamingTheField) {
  const ArmLinkConfig c = arm_link_config_with_patch(
      nlohmann::json::parse(
          R"({"joints":{"elbow":{"positive_dir":0,"velocity_offset_rad_s":-1.5}}})"),
      "mine.json");
  EXPECT_EQ(c.joint[1].positive_dir, 0);
  EXPECT_DOUBLE_EQ(c.joint[1].velocity_offset_rad_s, -1.5);
  EXPECT_EQ(encode_currents(c, {0, 0.5}).dir[0], 0);
  auto error = [](const std::string& patch) {
    try {
      arm_link_config_with_patch(nlohmann::json::parse(patch), "mine.json");
    } catch (const LinkConfigError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(error(R"({"joints":{"elbow":{"chanel":2}}})"),
            "mine.json: field 'joints.elbow.chanel': unknown field (a typo?)");
  EXPECT_EQ(error(R"({"joints":{"elbow":{"channel":2}}})"),
            "mine.json: field 'joints.elbow.channel': the shoulder already uses channel 2");
  EXPECT_EQ(error(R"({"joints":{"elbow":{"channel":3}}})"),
            "mine.json: field 'joints.elbow.channel': 3 is not one of 1, 2");
  EXPECT_EQ(error(R"({"joints":{"shoulder":{"current_gain_A":"3"}}})"),
            "mine.json: field 'joints.shoulder.current_gain_A': expected a number");
  EXPECT_EQ(error(R"({"joints":{"shoulder":{"current_gain_A":-1}}})").substr(0, 60),
            "mine.json: field 'joints.shoulder.current_gain_A': -1.000000");
  EXPECT_EQ(error(R"({"joints":{"shoulder":null}})"),
            "mine.json: field 'joints.shoulder': missing");
  EXPECT_EQ(error(R"({"version":3})"), "mine.json: field 'version': only version 2 is known");
  EXPECT_NE(error(R"({"version":1})").find("version 1 predates the board's enable fields"),
            std::string::npos);
  EXPECT_EQ(error(R"({"firmware":"2017"})")
                .rfind("mine.json: field 'firmware': expected \"late-2016\" ($ + 10 digits", 0),
            0u);
  EXPECT_EQ(error(R"({"trajectory_limits":{"max_speed_rad_s":{"elbow":50}}})"),
            "mine.json: field 'trajectory_limits.max_speed_rad_s.elbow': 50.000000 is outside "
            "[0.001000, 20.000000]");
  EXPECT_EQ(error(R"({"trajectory_limits":{"max_speed":1}})"),
            "mine.json: field 'trajectory_limits.max_speed': unknown field (a typo?)");
  EXPECT_DOUBLE_EQ(
      arm_link_config_with_patch(
          nlohmann::json::parse(R"({"trajectory_limits":{"range_margin_deg":5}})"), "m")
          .trajectory.range_margin_rad,
      5.0 * M_PI / 180.0);
  EXPECT_EQ(arm_link_config_with_patch(nlohmann::json::parse(R"({"firmware":"early-2016"})"), "m")
                .firmware,
            EsconFirmware::early_2016);
  EXPECT_EQ(error(R"({"pwm_max":20})"), "mine.json: field 'pwm_max': 20 is outside [26, 255]");
}

TEST(E3Protocol, ReferencesAndAnswersAsTheAuthorsProgramWroteThem) {
  EXPECT_EQ(encode_e3_reference({1.5708, 0.0}, {0.0, 0.0}), "R157,000,000,000,E");
  EXPECT_EQ(encode_e3_reference({0.123, 2.5}, {-0.57, 0.019}), "R012,250,-057,001,E");
  std::string err;
  const auto m =
      parse_e3_measurement("$,2496,0,157,0,-3,120,15,82,230,1,1,30,0,0,29,-1,-12,40,0\r\n", &err);
  ASSERT_TRUE(m) << err;
  EXPECT_EQ(m->time_ms, 2496);
  EXPECT_DOUBLE_EQ(m->joint[0].theta_ref_rad, 1.57);
  EXPECT_DOUBLE_EQ(m->joint[0].integral_error_rad_s, -0.03);
  EXPECT_DOUBLE_EQ(m->joint[0].current_A, 0.82);
  EXPECT_EQ(m->joint[0].pwm, 230);
  EXPECT_DOUBLE_EQ(m->joint[1].dtheta_rad_s, -0.01);
  // The logs' rows (no prefix) and the thesis text's "S," prefix read the same.
  EXPECT_TRUE(
      parse_e3_measurement("2496,0,157,0,-3,120,15,82,230,1,1,30,0,0,29,-1,-12,40,0", &err));
  EXPECT_TRUE(
      parse_e3_measurement("S,2496,0,157,0,-3,120,15,82,230,1,1,30,0,0,29,-1,-12,40,0", &err));
  EXPECT_FALSE(parse_e3_measurement("2496,0,157", &err));
  EXPECT_EQ(err, "expected 19 integer fields, found 3");
  EXPECT_FALSE(
      parse_e3_measurement("2496,1,157,0,-3,120,15,82,230,1,1,30,0,0,29,-1,-12,40,0", &err));
  EXPECT_EQ(err, "joint id 1 where 0 (shoulder) was expected");
  E3Measurement w = *m;
  EXPECT_EQ(encode_e3_row(w), "2496,0,157,0,-3,120,15,82,230,1,1,30,0,0,29,-1,-12,40,0");
}

TEST(ArmLog, RowsReadBackToTheVeryDoubles) {
  ArmLogRecord r;
  r.t_s = 0.1 + 0.2;  // 0.30000000000000004
  r.tick = 1234567;
  r.mode = ArmMode::admittance;
  r.fault = 3;  // silence
  r.enabled = true;
  r.human_torque_Nm = -1.0 / 3.0;
  r.tick_us = 12.345678901234567;
  r.joint[0] = {M_PI / 7, -1e-300, 5e-324,        1,   1023, 512, 0.1, 0.2,
                0.3,      1e-17,   -0.9499999999, 230, 1,    1};
  r.joint[1] = {1.0, 2.0, 3.0, -1, -1, -1, 4.0, 5.0, 6.0, 7.0, 8.0, 0, 0, 0};
  std::string line;
  append_arm_log_row(r, line);
  ArmLogRecord back;
  std::string err;
  ASSERT_TRUE(parse_arm_log_row(line, back, &err)) << err;
  EXPECT_EQ(back.t_s, r.t_s);
  EXPECT_EQ(back.tick, r.tick);
  EXPECT_EQ(back.mode, r.mode);
  EXPECT_EQ(back.fault, r.fault);
  EXPECT_EQ(back.human_torque_Nm, r.human_torque_Nm);
  EXPECT_EQ(back.tick_us, r.tick_us);
  EXPECT_EQ(back.joint[0].theta_rad, r.joint[0].theta_rad);
  EXPECT_EQ(back.joint[0].dtheta_rad_s, r.joint[0].dtheta_rad_s);
  EXPECT_EQ(back.joint[0].current_meas_A, r.joint[0].current_meas_A);
  EXPECT_EQ(back.joint[0].integral_error_rad_s, r.joint[0].integral_error_rad_s);
  EXPECT_EQ(back.joint[0].current_cmd_A, r.joint[0].current_cmd_A);
  EXPECT_EQ(back.joint[0].pwm, 230);
  EXPECT_EQ(back.joint[1].angle_counts, -1);
  EXPECT_EQ(back.joint[0].on, 1);  // the enable digit sent, per joint
  EXPECT_EQ(back.joint[1].on, 0);
  EXPECT_EQ(arm_log_header().substr(0, 16), "# axo-arm-log 2\n");
  EXPECT_EQ(std::count(line.begin(), line.end(), ','), 35);  // 36 columns
  EXPECT_NE(arm_log_header().find(",shoulder.dir,shoulder.on,elbow.theta_rad,"), std::string::npos);
  EXPECT_FALSE(parse_arm_log_row("1,2,3", back, &err));
  EXPECT_EQ(err, "expected 36 fields, found 3");
  // A version 1 row (no enable digits) still reads; each joint's `on` is the row's `enabled`.
  EXPECT_EQ(arm_log_header(1).substr(0, 16), "# axo-arm-log 1\n");
  std::string v1 = line.substr(0, line.size() - 1);
  v1.erase(v1.rfind(','));                                   // elbow.on
  const std::size_t shoulder_on = v1.find(",230,1,1,") + 7;  // after ",230,1,"
  v1.erase(shoulder_on, 2);
  ASSERT_TRUE(parse_arm_log_row(v1, back, &err, 1)) << err << ": " << v1;
  EXPECT_EQ(back.joint[0].pwm, 230);
  EXPECT_EQ(back.joint[1].current_cmd_A, 8.0);
  EXPECT_EQ(back.joint[0].on, 1);
  EXPECT_EQ(back.joint[1].on, 1);
  std::string bad = line;
  bad.replace(bad.find("admittance"), 10, "juggling");
  EXPECT_FALSE(parse_arm_log_row(bad, back, &err));
  EXPECT_EQ(err, "column 'mode': unknown mode 'juggling'");
}

TEST(TrajectoryFile, TheSplineReproducesACubicAndItsDerivatives) {
  // Waypoints of a cubic in time: the interpolating cubic spline contains it exactly, so the
  // reference, velocity and acceleration are the polynomial's (an independent closed form).
  auto q = [](double t) { return 0.3 + 0.2 * t + 0.15 * t * t - 0.04 * t * t * t; };
  auto dq = [](double t) { return 0.2 + 0.3 * t - 0.12 * t * t; };
  auto ddq = [](double t) { return 0.3 - 0.24 * t; };
  axo::test::TempDir d("traj");
  {
    std::ofstream f(d / "t.csv");
    f << "elbow_rad, time_s ,shoulder_rad\r\n";  // any order, blanks, CRLF
    for (int k = 0; k <= 30; ++k) {
      const double t = 0.1 * k;
      f << q(t) + 0.5 << "," << t << "," << q(t) << "\r\n";
    }
  }
  const JointTrajectory tr = read_trajectory_file(d / "t.csv", Interpolation::spline);
  for (double t : {0.05, 0.77, 1.5, 2.33, 2.95}) {
    const auto r = tr.at(t);
    EXPECT_NEAR(r[0].theta_rad, q(t), 1e-9) << t;
    EXPECT_NEAR(r[1].theta_rad, q(t) + 0.5, 1e-9) << t;
    EXPECT_NEAR(r[0].dtheta_rad_s, dq(t), 1e-8) << t;
    EXPECT_NEAR(r[0].ddtheta_rad_s2, ddq(t), 1e-6) << t;
  }
  const auto end = tr.at(10.0);  // after the end: the last point at rest
  EXPECT_DOUBLE_EQ(end[0].theta_rad, q(3.0));
  EXPECT_EQ(end[0].dtheta_rad_s, 0.0);
  EXPECT_DOUBLE_EQ(tr.at(-1.0)[1].theta_rad, q(0) + 0.5);
}

TEST(TrajectoryFile, TheMonotoneInterpolantHasTheHandWorkedPchipSlopes) {
  // Waypoints (0, 0), (1, 1), (2, 3): secants 1 and 2. Interior slope: the weighted harmonic mean
  // (w1 + w2) / (w1 / 1 + w2 / 2) with w1 = w2 = 3, i.e. 4/3; end slopes one-sided:
  // ((2 + 1) 1 - 2) / 2 = 0.5 and ((2 + 1) 2 - 1) / 2 = 2.5.
  const JointTrajectory tr({0.0, 1.0, 2.0}, {{{0.0, 0.5}}, {{1.0, 0.5}}, {{3.0, 0.5}}});
  ASSERT_EQ(tr.interpolation(), Interpolation::monotone);
  EXPECT_NEAR(tr.waypoint_slopes_rad_s()[0][0], 0.5, 1e-15);
  EXPECT_NEAR(tr.waypoint_slopes_rad_s()[1][0], 4.0 / 3.0, 1e-15);
  EXPECT_NEAR(tr.waypoint_slopes_rad_s()[2][0], 2.5, 1e-15);
  // At t = 0.5 the Hermite basis is 1/2, 1/8, 1/2, -1/8: 0.5/8 + 1/2 - (4/3)/8.
  const auto r = tr.at(0.5);
  EXPECT_NEAR(r[0].theta_rad, 0.0625 + 0.5 - 1.0 / 6.0, 1e-15);
  // Its velocity there: (3/2 - 6/4 ... ) = the basis' derivatives -3/2, -1/4, 3/2, -1/4.
  EXPECT_NEAR(r[0].dtheta_rad_s, -0.25 * 0.5 + 1.5 - 0.25 * 4.0 / 3.0, 1e-14);
  // A flat joint stays flat.
  EXPECT_EQ(r[1].theta_rad, 0.5);
  EXPECT_EQ(r[1].dtheta_rad_s, 0.0);
}

TEST(TrajectoryFile, TheMonotoneInterpolantNeverLeavesItsWaypointsWhereTheSplineSwings) {
  // A step between two close waypoints: the spline swings far below and above; the monotone
  // interpolant stays between each pair of neighbouring waypoints.
  const std::vector<double> t{0.0, 0.5, 0.51, 3.0};
  const std::vector<std::array<double, 2>> th{
      {{0.2, 0.3}}, {{0.2, 0.3}}, {{0.2, 2.0}}, {{0.2, 2.0}}};
  const JointTrajectory mono(t, th), spline(t, th, Interpolation::spline);
  double lo = 1e9, hi = -1e9, spline_lo = 1e9;
  for (double x = 0; x <= 3.0; x += 1e-4) {
    const double e = mono.at(x)[1].theta_rad;
    lo = std::min(lo, e);
    hi = std::max(hi, e);
    spline_lo = std::min(spline_lo, spline.at(x)[1].theta_rad);
    if (x < 0.5) {
      EXPECT_EQ(e, 0.3) << x;
    }
    if (x > 0.5101) {
      EXPECT_EQ(e, 2.0) << x;
    }
    EXPECT_EQ(mono.at(x)[0].theta_rad, 0.2);
  }
  EXPECT_GE(lo, 0.3);
  EXPECT_LE(hi, 2.0);
  EXPECT_LT(spline_lo, -1.0);  // what the spline does with the same waypoints
}

TEST(TrajectoryCheck, TheWholeReferenceIsCheckedAsPlayedNamingTimeAndJoint) {
  // The configured defaults (configs/arm-link.json): 2 deg margin, 3 rad/s, 20 rad/s^2.
  const TrajectoryLimits lim =
      arm_link_config_from_json(default_arm_link_json(), "defaults").trajectory;
  ASSERT_DOUBLE_EQ(lim.range_margin_rad, 2.0 * M_PI / 180.0);
  ASSERT_EQ(lim.max_speed_rad_s, (std::array<double, 2>{3.0, 3.0}));
  ASSERT_EQ(lim.max_acceleration_rad_s2, (std::array<double, 2>{20.0, 20.0}));
  auto error = [&](const JointTrajectory& tr) {
    try {
      check_trajectory(tr, lim, 0.010, "t.csv");
    } catch (const TrajectoryError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  // The step: every waypoint in range, but the elbow moves 1.7 rad in 10 ms (its acceleration
  // at the step's start is the first thing out of bounds).
  const std::vector<double> t{0.0, 0.5, 0.51, 3.0};
  const std::vector<std::array<double, 2>> th{
      {{0.2, 0.3}}, {{0.2, 0.3}}, {{0.2, 2.0}}, {{0.2, 2.0}}};
  EXPECT_EQ(error(JointTrajectory(t, th))
                .rfind("t.csv: at t = 0.5000 s the elbow's reference acceleration 102000", 0),
            0u)
      << error(JointTrajectory(t, th));
  // The spline through the same waypoints leaves the range first.
  EXPECT_NE(
      error(JointTrajectory(t, th, Interpolation::spline)).find("the elbow's reference angle"),
      std::string::npos);
  // 0.3 -> 2.617 rad in 0.2 s: 11.6 rad/s on average.
  const std::string fast = bang_bang_jerk_trajectory_text({0.2, 0.2}, {0.3, 2.617}, 0.2, 100.0);
  axo::test::TempDir d("traj-check");
  std::ofstream(d / "fast.csv") << fast;
  EXPECT_NE(error(read_trajectory_file(d / "fast.csv")).find("the elbow's reference "),
            std::string::npos)
      << error(read_trajectory_file(d / "fast.csv"));
  // With a generous acceleration limit, it is the speed.
  TrajectoryLimits fast_ok = lim;
  fast_ok.max_acceleration_rad_s2 = {1e4, 1e4};
  try {
    check_trajectory(read_trajectory_file(d / "fast.csv"), fast_ok, 0.010, "fast.csv");
    ADD_FAILURE() << "accepted";
  } catch (const TrajectoryError& e) {
    EXPECT_NE(std::string(e.what()).find("the elbow's reference speed"), std::string::npos)
        << e.what();
  }
  // The bundled test trajectory passes; its end within 1 deg of the elbow's 150 deg does not.
  std::ofstream(d / "ok.csv") << bang_bang_jerk_trajectory_text({0.2, 0.6}, {0.3, 1.3}, 3.0, 100.0);
  EXPECT_EQ(error(read_trajectory_file(d / "ok.csv")), "(accepted)");
  const double near_end = 149.0 * M_PI / 180.0;
  std::ofstream(d / "edge.csv") << bang_bang_jerk_trajectory_text({0.2, 0.2}, {2.0, near_end}, 3.0,
                                                                  100.0);
  EXPECT_NE(error(read_trajectory_file(d / "edge.csv")).find("the elbow's reference angle 148.0"),
            std::string::npos)
      << error(read_trajectory_file(d / "edge.csv"));
  // An acceleration limit: a 0.5 rad smooth move in 0.6 s needs about 11 rad/s^2.
  TrajectoryLimits tight = lim;
  tight.max_acceleration_rad_s2 = {5.0, 5.0};
  std::ofstream(d / "acc.csv") << bang_bang_jerk_trajectory_text({0.2, 0.7}, {0.3, 0.3}, 0.6,
                                                                 100.0);
  try {
    check_trajectory(read_trajectory_file(d / "acc.csv"), tight, 0.010, "acc.csv");
    ADD_FAILURE() << "accepted";
  } catch (const TrajectoryError& e) {
    EXPECT_NE(std::string(e.what()).find("the shoulder's reference acceleration"),
              std::string::npos)
        << e.what();
  }
}

TEST(TrajectoryFile, TwoWaypointsAreAStraightLineAtConstantSpeed) {
  // Degree 1: velocity the slope, no acceleration (the fuzzer found that asking Eigen for the
  // second derivative of a degree-1 spline read past its buffer).
  const JointTrajectory tr({0.0, 2.0}, {{{0.2, 0.4}}, {{0.6, 1.4}}});
  const auto r = tr.at(0.5);
  EXPECT_NEAR(r[0].theta_rad, 0.3, 1e-12);
  EXPECT_NEAR(r[1].dtheta_rad_s, 0.5, 1e-12);
  EXPECT_NEAR(r[1].ddtheta_rad_s2, 0.0, 1e-12);
  const JointTrajectory q({0.0, 1.0, 2.0}, {{{0.2, 0.4}}, {{0.3, 0.9}}, {{0.6, 1.4}}});  // degree 2
  EXPECT_TRUE(std::isfinite(q.at(1.5)[1].ddtheta_rad_s2));
}

TEST(TrajectoryFile, BadFilesAreRefusedWithFileAndLine) {
  axo::test::TempDir d("traj-bad");
  auto error = [&](const std::string& text) {
    std::ofstream(d / "t.csv") << text;
    try {
      read_trajectory_file(d / "t.csv");
    } catch (const TrajectoryError& e) {
      return std::string(e.what()).substr((d / "t.csv").size());
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(error(""), ":1: empty file (expected the header time_s,shoulder_rad,elbow_rad)");
  EXPECT_EQ(error("time_s,shoulder\n"),
            ":1: header lacks column 'shoulder_rad' (expected time_s,shoulder_rad,elbow_rad)");
  EXPECT_EQ(error("time_s,shoulder_rad,elbow_rad\n0,0,0\n"), ":2: needs at least two waypoints");
  EXPECT_EQ(error("time_s,shoulder_rad,elbow_rad\n0,0,0\n0.1,0,abc\n"),
            ":3: column 'elbow_rad': 'abc' is not a number");
  EXPECT_EQ(error("time_s,shoulder_rad,elbow_rad\n0,0,0\n0.1,0\n"),
            ":3: expected 3 fields, found 2");
  EXPECT_EQ(error("time_s,shoulder_rad,elbow_rad\n0,0,0\n0,0,0.1\n"),
            ":3: time_s 0 does not increase");
  EXPECT_EQ(error("time_s,shoulder_rad,elbow_rad\n0,0,0\n1,0,inf\n"),
            ":3: column 'elbow_rad': not finite");
  EXPECT_EQ(error("time_s,shoulder_rad,elbow_rad\n0,0,0\n1,0,3\n").substr(0, 50),
            ":3: elbow_rad 3 is outside the joint's range of mo");
  EXPECT_THROW(read_trajectory_file(d / "missing.csv"), TrajectoryError);
}

TEST(EsconLink, NoFrameOnTheWireAsksForMoreThanTheDriversLimits) {
  // Currents over +-2x each driver's limit, sent through the link on a pseudo-terminal; every
  // frame read back from the wire (strictly decoded) asks for at most the limit, never a rounding
  // above it, and every enabled frame enables both drivers.
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(::grantpt(master), 0);
  ASSERT_EQ(::unlockpt(master), 0);
  const std::string device = ::ptsname(master);
  const ArmLinkConfig cfg = arm_link_config_from_json(default_arm_link_json(), "defaults");
  EsconLink link(SerialSpec{device, 115200}, cfg, {50.0, 50.0});
  const double lim[2] = {axo::runtime::kSafetyLimits[0].max_current_A,
                         axo::runtime::kSafetyLimits[1].max_current_A};
  constexpr int kSteps = 2000;
  std::string wire;
  int frames = 0;
  double largest[2] = {0, 0};
  for (int k = -kSteps; k <= kSteps; ++k) {
    LinkCommand c;
    c.enable = {true, true};
    c.current_A = {2.0 * lim[0] * k / kSteps, -2.0 * lim[1] * k / kSteps};
    link.send(c);
    char buf[64];
    const ssize_t n = ::read(master, buf, sizeof buf);
    ASSERT_EQ(n, 11) << k;
    const auto cmd = decode_escon_command(std::string_view(buf, 11));
    ASSERT_TRUE(cmd) << std::string(buf, 11);
    EXPECT_EQ(cmd->on, (std::array<int, 2>{1, 1}));
    const auto i = decode_currents(cfg, *cmd);
    for (int j = 0; j < 2; ++j) {
      EXPECT_LE(std::abs(i[j]), lim[j]) << "joint " << j << " asked " << c.current_A[j] << " A";
      EXPECT_LE(std::abs(i[j]), std::abs(c.current_A[j]));  // toward zero, never away
      largest[j] = std::max(largest[j], std::abs(i[j]));
    }
    ++frames;
  }
  std::printf("%d frames: largest %.4f A shoulder (limit %.2f), %.4f A elbow (limit %.2f)\n",
              frames, largest[0], lim[0], largest[1], lim[1]);
  // The clamp still reaches within one PWM step of each limit.
  EXPECT_GT(largest[0], lim[0] - cfg.joint[0].current_gain_A / cfg.pwm_full_scale);
  EXPECT_GT(largest[1], lim[1] - cfg.joint[1].current_gain_A / cfg.pwm_full_scale);
  ::close(master);
}
