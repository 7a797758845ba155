// The readers: every malformed case gets the exact error naming file, line and problem; layout
// variations (CRLF, blanks, column order) are accepted.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>

#include "axo/arm/arm_log_format.hpp"
#include "axo/ident/io/controller_log.hpp"
#include "axo/ident/io/input_error.hpp"
#include "axo/ident/io/input_log.hpp"
#include "axo/ident/io/kincom_export.hpp"
#include "axo/ident/io/motor_log.hpp"
#include "axo/ident/io/myo_log.hpp"
#include "axo/ident/io/numeric_csv.hpp"
#include "axo/ident/io/session_manifest.hpp"
#include "support/process.hpp"

namespace fs = std::filesystem;
using namespace axo::ident;

namespace {

using axo::test::TempDir;

/// Runs f and returns the InputError's message with the temp folder replaced by "<dir>".
template <class F>
std::string error_of(const TempDir& dir, F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    std::string m = e.what();
    const std::string d = dir.path().string() + "/";
    for (auto pos = m.find(d); pos != std::string::npos; pos = m.find(d))
      m.replace(pos, d.size(), "<dir>/");
    return m;
  }
  return "(no error)";
}

const std::string kMotorHeader = "time,angle,velocity,current\n";

}  // namespace

TEST(MotorLogReader, ReadsIntoSiUnitsWithLayoutLeniency) {
  TempDir d;
  // CRLF, blanks around fields, a blank line, columns reordered, no trailing newline.
  const auto p = d.write("m.log",
                         "current, time ,angle,velocity\r\n0.5, 100, 90.0 ,10\r\n\r\n-0.25,110,"
                         "90.296,12.5");
  const MotorLog log = read_motor_log(p, AngleUnitChoice::detect);
  ASSERT_EQ(log.size(), 2u);
  EXPECT_EQ(log.angle_unit, AngleUnit::degrees);
  EXPECT_TRUE(log.angle_unit_detected);
  EXPECT_DOUBLE_EQ(log.time_s[1], 0.110);
  EXPECT_DOUBLE_EQ(log.angle_joint_rad[0], std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(log.velocity_motor_rad_s[1], 12.5);
  EXPECT_DOUBLE_EQ(log.current_A[1], -0.25);
  EXPECT_EQ(log.line[1], 4);
}

TEST(MotorLogReader, DetectsRadiansFromTheAdcStep) {
  TempDir d;
  const auto p =
      d.write("m.log", kMotorHeader + "0,0.7394,-1.5,0\n10,0.7443,-0.9,0\n20,0.7492,0,0\n");
  const MotorLog log = read_motor_log(p);
  EXPECT_EQ(log.angle_unit, AngleUnit::radians);
  EXPECT_DOUBLE_EQ(log.angle_joint_rad[0], 0.7394);
  EXPECT_EQ(read_motor_log(p, AngleUnitChoice::degrees).angle_unit, AngleUnit::degrees);
}

struct BadCase {
  const char* name;
  std::string text;
  std::string message;
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class MotorLogBad : public ::testing::TestWithParam<BadCase> {};

TEST_P(MotorLogBad, ExactMessage) {
  TempDir d;
  const auto p = d.write("m.log", GetParam().text);
  EXPECT_EQ(error_of(d, [&] { read_motor_log(p, AngleUnitChoice::degrees); }), GetParam().message);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, MotorLogBad,
    ::testing::Values(
        BadCase{"empty", "",
                "<dir>/m.log:1: empty file: expected a header line 'time,angle,velocity,current'"},
        BadCase{"header_only", kMotorHeader, "<dir>/m.log:2: no data rows after the header"},
        BadCase{"short_row", kMotorHeader + "0,1,2,3\n10,1,2\n",
                "<dir>/m.log:3: row has fewer than the 4 fields of 'time,angle,velocity,current'"},
        BadCase{"long_row", kMotorHeader + "0,1,2,3,4\n",
                "<dir>/m.log:2: row has more than the 4 fields of 'time,angle,velocity,current'"},
        BadCase{"non_number", kMotorHeader + "0,1,2,3\n10,abc,2,3\n",
                "<dir>/m.log:3: column 'angle': 'abc' is not a number"},
        BadCase{"trailing_junk", kMotorHeader + "0,1,2,3x\n",
                "<dir>/m.log:2: column 'current': '3x' is not a number"},
        BadCase{"empty_field", kMotorHeader + "0,,2,3\n",
                "<dir>/m.log:2: column 'angle': empty field"},
        BadCase{"nan", kMotorHeader + "0,1,nan,3\n",
                "<dir>/m.log:2: column 'velocity': 'nan' is not finite"},
        BadCase{"inf", kMotorHeader + "0,1,2,-inf\n",
                "<dir>/m.log:2: column 'current': '-inf' is not finite"},
        BadCase{"huge", kMotorHeader + "0,1,2,1e999\n",
                "<dir>/m.log:2: column 'current': '1e999' is out of range"},
        BadCase{"backwards", kMotorHeader + "10,1,2,3\n20,1,2,3\n15,1,2,3\n",
                "<dir>/m.log:4: column 'time': 15 ms is before the previous row's 20 ms (time "
                "going backwards)"},
        BadCase{"repeat_time", kMotorHeader + "10,1,2,3\n10,1,2,3\n",
                "<dir>/m.log:3: column 'time': 10 ms repeats the previous row's time"},
        BadCase{"fractional_ms", kMotorHeader + "10.5,1,2,3\n",
                "<dir>/m.log:2: column 'time': 10.5 is not a whole, non-negative number of "
                "milliseconds"},
        BadCase{"repeated_header", kMotorHeader + "10,1,2,3\n" + kMotorHeader + "20,1,2,3\n",
                "<dir>/m.log:3: the header is repeated (two logs concatenated?)"},
        BadCase{"duplicate_column", "time,angle,velocity,time\n0,1,2,3\n",
                "<dir>/m.log:1: column 'time' appears twice in the header"},
        BadCase{"missing_column", "time,angle,velocity\n0,1,2\n",
                "<dir>/m.log:1: header lacks column 'current' (expected "
                "'time,angle,velocity,current')"},
        BadCase{"extra_column", "time,angle,velocity,current,torque\n0,1,2,3,4\n",
                "<dir>/m.log:1: unexpected column 'torque' in header (expected "
                "'time,angle,velocity,current')"},
        BadCase{"no_header", "0,1,2,3\n10,1,2,3\n",
                "<dir>/m.log:1: no header line: expected 'time,angle,velocity,current'"},
        BadCase{"wrong_delimiter", "time;angle;velocity;current\n0;1;2;3\n",
                "<dir>/m.log:1: unexpected column 'time;angle;velocity;current' in header "
                "(expected 'time,angle,velocity,current')"},
        BadCase{
            "absurd_current", kMotorHeader + "0,1,2,300\n",
            "<dir>/m.log:2: column 'current': 300 A is outside the plausible range [-10, 10] A"},
        BadCase{"absurd_velocity", kMotorHeader + "0,1,-5000,0\n",
                "<dir>/m.log:2: column 'velocity': -5000 rad/s is outside the plausible range "
                "[-400, 400] rad/s"},
        BadCase{"absurd_angle", kMotorHeader + "0,720,0,0\n",
                "<dir>/m.log:2: column 'angle': 720 deg is outside the plausible range [-360, 360] "
                "deg"},
        BadCase{"binary", kMotorHeader + "0,1,2,3\n" + std::string("\x01\x00\xff", 3),
                "<dir>/m.log:3: binary content (NUL byte): not a text log"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(MotorLogReader, MissingFileIsNamed) {
  TempDir d;
  EXPECT_EQ(error_of(d, [&] { read_motor_log((d.path() / "nope.log").string()); }),
            "<dir>/nope.log: cannot open: No such file or directory");
}

TEST(MotorLogReader, AmbiguousUnitIsRefusedWhenDetecting) {
  TempDir d;
  const auto p = d.write("m.log", kMotorHeader + "0,1.0,0,0\n10,1.0,0,0\n");
  EXPECT_EQ(error_of(d, [&] { read_motor_log(p); }),
            "<dir>/m.log: cannot tell whether the angle is in degrees or radians (it never moves "
            "and stays within +-2 pi); give the unit explicitly");
}

TEST(InputLogReader, ReadsCommandsAndMapsPwmToCurrent) {
  TempDir d;
  const auto p =
      d.write("i.log", "on1,dir1,pwm1,on2,dir2,pwm2\n1,0.0,25.0,0,1,1.0\n1,1.0,46.0,0,1,1.0\n");
  const InputLog log = read_input_log(p);
  ASSERT_EQ(log.size(), 2u);
  EXPECT_TRUE(log.command[1][0].enabled);
  EXPECT_TRUE(log.command[1][0].positive);
  EXPECT_FALSE(log.command[1][1].enabled);
  const CurrentCommandMapping elbow_rs{1.0, 0.4};
  EXPECT_NEAR(current_reference_A(log.command[1][0], elbow_rs), 0.4 + 21.0 / 205.0, 1e-15);
  EXPECT_NEAR(current_reference_A(log.command[0][0], elbow_rs), -0.4, 1e-15);
  EXPECT_EQ(current_reference_A(log.command[1][1], elbow_rs), 0.0);  // disabled
  const DriverCommand c = encode_current_reference(0.5, elbow_rs);
  EXPECT_EQ(c.pwm, 46.0);
  EXPECT_TRUE(c.positive);
}

TEST(InputLogReader, RefusesBadFlagsAndPwm) {
  TempDir d;
  const std::string h = "on1,dir1,pwm1,on2,dir2,pwm2\n";
  EXPECT_EQ(error_of(d, [&] { read_input_log(d.write("a.log", h + "2,0,25,0,1,1\n")); }),
            "<dir>/a.log:2: column 'on1': 2 is outside [0, 1]");
  EXPECT_EQ(error_of(d, [&] { read_input_log(d.write("b.log", h + "1,0.5,25,0,1,1\n")); }),
            "<dir>/b.log:2: column 'dir1': 0.5 is not an integer");
  EXPECT_EQ(error_of(d, [&] { read_input_log(d.write("c.log", h + "1,0,300,0,1,1\n")); }),
            "<dir>/c.log:2: column 'pwm1': 300 (8-bit PWM) is outside the plausible range [0, 255] "
            "(8-bit PWM)");
}

TEST(ControllerLogReader, ReadsTheThesisRowsWithOrWithoutTheirPrefix) {
  TempDir d;
  // docs/reference/formats.md#controller-logs: 19 integers, shoulder id 0 then elbow id 1; the
  // serial answer's "$," prefix and the thesis text's "S," are accepted as well.
  const auto p = d.write("c.log",
                         "1000,0,157,10,-3,150,12,85,120,1,1,100,0,0,99,-5,-20,60,0\r\n"
                         "$,1005,0,157,10,-3,151,12,85,120,1,1,100,0,0,99,-5,-20,60,0\n"
                         "S,1010,0,157,10,-3,151,12,85,120,1,1,100,0,0,99,-5,-20,60,0");
  const ControllerLog log = read_controller_log(p);
  ASSERT_EQ(log.size(), 3u);
  EXPECT_EQ(log.format, ControllerLogFormat::thesis);
  EXPECT_DOUBLE_EQ(log.time_s[1], 1.005);
  EXPECT_DOUBLE_EQ(log.joint[0][0].theta_ref_rad, 1.57);
  EXPECT_DOUBLE_EQ(log.joint[1][1].theta_rad, 0.99);
  EXPECT_DOUBLE_EQ(log.joint[1][1].current_A, -0.2);
  EXPECT_EQ(log.joint[0][0].dir, 1);
  EXPECT_EQ(error_of(d,
                     [&] {
                       read_controller_log(d.write(
                           "x.log", "1000,1,157,10,-3,150,12,85,120,1,1,100,0,0,99,-5,-20,60,0\n"));
                     }),
            "<dir>/x.log:1: joint id 1 where 0 (shoulder) was expected");
  EXPECT_EQ(error_of(d, [&] { read_controller_log(d.write("y.log", "1000,0,157\n")); }),
            "<dir>/y.log:1: expected 19 integer fields, found 3");
  EXPECT_EQ(error_of(d,
                     [&] {
                       read_controller_log(
                           d.write("z.log",
                                   "1000,0,157,10,-3,150,12,85,120,1,1,100,0,0,99,-5,-20,60,0\n"
                                   "1000,0,157,10,-3,150,12,85,120,1,1,100,0,0,99,-5,-20,60,0\n"));
                     }),
            "<dir>/z.log:2: time 1.000000 s does not increase (previous row 1.000000 s)");
  EXPECT_EQ(error_of(d,
                     [&] {
                       read_controller_log(d.write(
                           "w.log", "1000,0,157,10,-3,150,12,85,300,1,1,100,0,0,99,-5,-20,60,0\n"));
                     }),
            "<dir>/w.log:1: shoulder pwm 300 outside 0-255 (8-bit PWM)");
}

TEST(ControllerLogReader, ReadsAxoArmsOwnLogLosslessly) {
  TempDir d;
  axo::arm::ArmLogRecord r;
  r.t_s = 0.01;
  r.tick = 1;
  r.joint[0].theta_rad = 0.1 + 0.2;
  r.joint[1].current_cmd_A = 1.0 / 3.0;
  r.joint[1].pwm = 93;
  std::string text = axo::arm::arm_log_header() + "# axo-arm start: test\n";
  axo::arm::append_arm_log_row(r, text);
  r.t_s = 0.02;
  r.tick = 2;
  axo::arm::append_arm_log_row(r, text);
  const ControllerLog log = read_controller_log(d.write("arm.log", text));
  EXPECT_EQ(log.format, ControllerLogFormat::axo_arm);
  ASSERT_EQ(log.size(), 2u);
  EXPECT_EQ(log.joint[0][0].theta_rad, 0.1 + 0.2);  // the very double
  EXPECT_EQ(log.joint[1][1].current_A, 1.0 / 3.0);
  EXPECT_EQ(log.records[1].tick, 2);
  ASSERT_EQ(log.events.size(), 1u);
  EXPECT_EQ(log.events[0], "axo-arm start: test");
  EXPECT_EQ(
      error_of(
          d, [&] { read_controller_log(d.write("b.log", axo::arm::arm_log_header() + "1,2\n")); }),
      "<dir>/b.log:3: expected 36 fields, found 2");
}
TEST(MyoReaders, ReadEmgAndImu) {
  TempDir d;
  const auto e = d.write("s_emg0.csv",
                         "time,pod1,pod2,pod3,pod4,pod5,pod6,pod7,pod8\n"
                         "1485951230.1234,-3,5,12,-128,7,0,1,-2\n"
                         "1485951230.1234,127,5,12,-128,7,0,1,-2\n");
  const MyoEmgLog emg = read_myo_emg(e);
  ASSERT_EQ(emg.size(), 2u);  // a shared packet time is fine
  EXPECT_EQ(emg.pod[0][3], -128);
  EXPECT_EQ(emg.pod[1][0], 127);
  const auto i =
      d.write("s_imu0.csv", "time,ax,ay,az,gx,gy,gz\n1485951230.13,0.02,-0.98,0.11,1.5,-0.3,0.0\n");
  const MyoImuLog imu = read_myo_imu(i);
  EXPECT_NEAR(imu.accel_m_s2[0][1], -0.98 * kStandardGravity_m_s2, 1e-12);
  EXPECT_NEAR(imu.gyro_rad_s[0][0], 1.5 * std::numbers::pi / 180, 1e-15);
}

TEST(MyoReaders, RefuseAbsurdSamples) {
  TempDir d;
  const std::string h = "time,pod1,pod2,pod3,pod4,pod5,pod6,pod7,pod8\n";
  EXPECT_EQ(
      error_of(d, [&] { read_myo_emg(d.write("a.csv", h + "1485951230.1,300,0,0,0,0,0,0,0\n")); }),
      "<dir>/a.csv:2: column 'pod1': 300 is outside [-128, 127]");
  EXPECT_EQ(
      error_of(d, [&] { read_myo_emg(d.write("b.csv", h + "1485951230.1,1.5,0,0,0,0,0,0,0\n")); }),
      "<dir>/b.csv:2: column 'pod1': 1.5 is not an integer");
  EXPECT_EQ(
      error_of(d,
               [&] {
                 read_myo_emg(d.write(
                     "c.csv", h + "1485951230.2,0,0,0,0,0,0,0,0\n1485951230.1,0,0,0,0,0,0,0,0\n"));
               }),
      "<dir>/c.csv:3: column 'time': 1485951230.1 s is before the previous row's 1485951230.2 s "
      "(time going backwards)");
  EXPECT_EQ(error_of(d,
                     [&] {
                       read_myo_imu(
                           d.write("d.csv", "time,ax,ay,az,gx,gy,gz\n1485951230.1,0,0,40,0,0,0\n"));
                     }),
            "<dir>/d.csv:2: column 'az': 40 g is outside the plausible range [-16, 16] g");
  EXPECT_EQ(
      error_of(
          d, [&] { read_myo_imu(d.write("e.csv", "time,ax,ay,az,gx,gy,gz\n12.5,0,0,1,0,0,0\n")); }),
      "<dir>/e.csv:2: column 'time': 12.5 s since the epoch is outside the plausible range [1e+09, "
      "1e+10] s since the epoch");
}

namespace {
const std::string kKinCom =
    "# kincom-export 1\n# subject: S01\n# exercise: extension\n# mode: isokinetic\n"
    "# speed_deg_s: 60\n# lever_arm_m: 0.22\n# sample_rate_hz: 100\n"
    "angle_deg,velocity_deg_s,force_n\n12.30,0.00,5.1\n13.0,60.0,10\n";
}

TEST(KinComReader, ReadsMetadataAndSignsTheTorque) {
  TempDir d;
  const KinComExport k = read_kincom_export(d.write("k.txt", kKinCom));
  EXPECT_EQ(k.subject, "S01");
  EXPECT_EQ(k.exercise, Exercise::extension);
  EXPECT_DOUBLE_EQ(k.sample_rate_Hz, 100.0);
  ASSERT_EQ(k.size(), 2u);
  EXPECT_DOUBLE_EQ(k.torque_Nm[1], -10 * 0.22);
  EXPECT_DOUBLE_EQ(k.angle_rad[0], 12.3 * std::numbers::pi / 180);
  EXPECT_EQ(k.line[0], 9);
}

TEST(KinComReader, RefusesBadMetadataAndRows) {
  TempDir d;
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = kKinCom;
    s.replace(s.find(from), from.size(), to);
    return s;
  };
  EXPECT_EQ(error_of(d, [&] { read_kincom_export(d.write("a.txt", with("extension", "curl"))); }),
            "<dir>/a.txt:3: unknown exercise 'curl' (expected flexion or extension)");
  EXPECT_EQ(
      error_of(d,
               [&] { read_kincom_export(d.write("b.txt", with("# sample_rate_hz: 100\n", ""))); }),
      "<dir>/b.txt: metadata key 'sample_rate_hz' is missing");
  EXPECT_EQ(
      error_of(
          d, [&] { read_kincom_export(d.write("c.txt", with("13.0,60.0,10", "13.0,60.0,-10"))); }),
      "<dir>/c.txt:10: column 'force_n': -10 N is outside the plausible range [0, 5000] N");
  EXPECT_EQ(
      error_of(d,
               [&] {
                 read_kincom_export(
                     d.write("e.txt", with("# kincom-export 1", "# kincom-export 2")));
               }),
      "<dir>/e.txt:1: expected the first line '# kincom-export 1', found '# kincom-export 2'");
  EXPECT_EQ(error_of(d, [&] { read_kincom_export(d.write("f.txt", with("0.22", "zero"))); }),
            "<dir>/f.txt:6: column 'lever_arm_m': 'zero' is not a number");
  EXPECT_EQ(error_of(d, [&] { read_kincom_export(d.write("g.txt", "")); }),
            "<dir>/g.txt:1: empty file: a Kin-Com export begins with the line '# kincom-export 1'");
}

namespace {
std::string manifest(const std::string& exercise_extra = "", const std::string& kincom = "k.txt") {
  return R"({"format":"axo-session","version":1,"subject":"S01","lever_arm_m":0.22,
    "bands":{"0":"upper-arm"},
    "exercises":[{"name":"flexion-1","role":"fit","kincom":")" +
         kincom + R"(","emg":{"0":"e0.csv"},"offset_s":null)" + exercise_extra + "}]}";
}
}  // namespace

TEST(SessionManifestReader, ResolvesPathsInsideItsFolder) {
  TempDir d;
  d.write("s/k.txt", kKinCom);
  d.write("s/e0.csv", "x");
  const SessionManifest m = read_session_manifest(d.write("s/session.json", manifest()));
  ASSERT_EQ(m.exercises.size(), 1u);
  EXPECT_EQ(m.exercises[0].role, ExerciseRole::fit);
  EXPECT_EQ(m.exercises[0].kincom_path, (d.path() / "s/k.txt").string());
  EXPECT_FALSE(m.exercises[0].offset_s.has_value());
  EXPECT_EQ(m.bands.at(0), "upper-arm");
}

TEST(SessionManifestReader, RefusesWithTheFieldNamed) {
  TempDir d;
  d.write("s/k.txt", kKinCom);
  d.write("s/e0.csv", "x");
  d.write("outside.txt", kKinCom);
  std::string bad_role = manifest();
  bad_role.replace(bad_role.find("\"fit\""), 5, "\"train\"");
  EXPECT_EQ(error_of(d, [&] { read_session_manifest(d.write("s/b.json", bad_role)); }),
            "<dir>/s/b.json: field 'exercises[0].role': Failed to match against any enum values.");
  EXPECT_EQ(
      error_of(d,
               [&] { read_session_manifest(d.write("s/c.json", manifest("", "../outside.txt"))); }),
      "<dir>/s/c.json: field 'exercises[0].kincom': '../outside.txt' points outside the manifest's "
      "folder");
  EXPECT_EQ(
      error_of(d, [&] { read_session_manifest(d.write("s/e.json", manifest("", "missing.txt"))); }),
      "<dir>/s/e.json: field 'exercises[0].kincom': file 'missing.txt' does not exist");
  EXPECT_EQ(
      error_of(
          d,
          [&] { read_session_manifest(d.write("s/f.json", "{\"format\": \"axo-session\",\n")); }),
      "<dir>/s/f.json:2: not valid JSON: parse error at line 2, column 1: syntax error while "
      "parsing object key - unexpected end of input; expected string literal");
  // Found by the fuzzer: a number beyond a double used to escape as nlohmann's own exception.
  EXPECT_EQ(error_of(d, [&] { read_session_manifest(d.write("s/h.json", "{\"a\": 1e99999}")); }),
            "<dir>/s/h.json: not valid JSON: number overflow parsing '1e99999'");
  std::string bad_band = manifest();
  bad_band.replace(bad_band.find("{\"0\":\"e0.csv\"}"), 14, "{\"1\":\"e0.csv\"}");
  EXPECT_EQ(error_of(d, [&] { read_session_manifest(d.write("s/g.json", bad_band)); }),
            "<dir>/s/g.json: field 'exercises[0].emg.1': band 1 is not declared in 'bands'");
}

// The readers stream large logs a block at a time: the streamed rows are the rows the
// in-memory parser gives, lines are counted across block boundaries, and a NUL byte deep in a
// file is found with its line.
TEST(StreamingReader, GivesTheRowsTheInMemoryParserGives) {
  TempDir d;
  std::string text = "velocity, time ,angle,current\r\n\r\n";
  for (int k = 0; k < 60000; ++k)  // about 1.7 MB: more than one of the reader's 1 MiB blocks
    text += std::to_string(0.5 * (k % 100)) + "," + std::to_string(k) + ",1.25e1,-0.0" +
            std::to_string(k % 10) + "\r\n";
  const std::string p = d.write("big.log", text);
  const std::vector<std::string> cols{"time", "angle", "velocity", "current"};
  const NumericTable table = parse_numeric_csv(p, text, cols);
  std::size_t row = 0;
  bool same = true;
  for_each_numeric_row(p, cols, {}, [&](long line, const double* v) {
    for (std::size_t c = 0; c < cols.size(); ++c) same = same && v[c] == table.at(row, c);
    same = same && line == table.line[row];
    ++row;
  });
  EXPECT_TRUE(same);
  EXPECT_EQ(row, 60000u);
  EXPECT_EQ(table.line.back(), 60002);
  EXPECT_EQ(read_motor_log(p).size(), 60000u);
}

TEST(StreamingReader, FindsANulByteDeepInTheFileWithItsLine) {
  TempDir d;
  std::string text = kMotorHeader;
  for (int k = 0; k < 50000; ++k) text += std::to_string(k) + ",10.0,0.5,0.01\n";
  text += "50000,10.0,0.5";
  text += '\0';
  text += "1\n";
  const std::string p = d.write("nul.log", text);
  EXPECT_EQ(error_of(d, [&] { read_motor_log(p); }),
            "<dir>/nul.log:50002: binary content (NUL byte): not a text log");
  EXPECT_EQ(error_of(d, [&] { read_myo_emg(p); }),
            "<dir>/nul.log:50002: binary content (NUL byte): not a text log");
}

// Each writer beside its reader: what it writes, the reader reads back.
TEST(WritersBesideReaders, EveryFormatReadsBackWhatItsWriterWrote) {
  TempDir d;
  MotorLogRows m{{0, 10, 20}, {1.5, 1.75, 2.0}, {0.1, -0.2, 0.30000000000000004}, {0.5, 0.6, 0.7}};
  const MotorLog ml = read_motor_log(d.write("m.log", motor_log_text(m)), AngleUnitChoice::degrees);
  ASSERT_EQ(ml.size(), 3u);
  EXPECT_EQ(ml.velocity_motor_rad_s[2], 0.30000000000000004);  // to the very double
  EXPECT_EQ(ml.current_A[1], 0.6);
  const std::vector<std::array<DriverCommand, 2>> cmds{
      {DriverCommand{true, true, 0.25}, DriverCommand{false, false, 0.5}}};
  const InputLog il = read_input_log(d.write("i.log", input_log_text(cmds)));
  ASSERT_EQ(il.size(), 1u);
  KinComExportRows k;
  k.subject = "S-1";
  k.exercise = Exercise::extension;
  k.speed_deg_s = 60;
  k.lever_arm_m = 0.22;
  k.angle_deg = {10.0, 10.6, 11.2};
  k.velocity_deg_s = {60, 60, 0};
  k.force_N = {12.3, 12.5, 12.4};
  const KinComExport ke = read_kincom_export(d.write("k.txt", kincom_export_text(k)));
  EXPECT_EQ(ke.subject, "S-1");
  EXPECT_EQ(ke.exercise, Exercise::extension);
  EXPECT_EQ(ke.lever_arm_m, 0.22);
  EXPECT_EQ(ke.sample_rate_Hz, 100.0);
  ASSERT_EQ(ke.size(), 3u);
  EXPECT_DOUBLE_EQ(ke.force_N[1], 12.5);
  EXPECT_LT(ke.torque_Nm[1], 0.0);  // extension: negative torque
  const MyoEmgLog e = read_myo_emg(
      d.write("e.csv", myo_emg_text({1.5e9, 1.5e9 + 0.0125},
                                    {{1, 2, 3, 4, 5, 6, 7, -128}, {0, 0, 0, 127, 0, 0, 0, 0}})));
  ASSERT_EQ(e.size(), 2u);
  EXPECT_EQ(e.pod[0][7], -128);
  EXPECT_EQ(e.pod[1][3], 127);
  MyoImuRows imu{{1.5e9, 1.5e9 + 0.02}, {{0, -1, 0}, {0.5, 0.25, -0.125}}, {{1, 2, 3}, {0, 0, 0}}};
  const MyoImuLog i = read_myo_imu(d.write("u.csv", myo_imu_text(imu)));
  ASSERT_EQ(i.size(), 2u);
  EXPECT_DOUBLE_EQ(i.accel_m_s2[1][0], 0.5 * kStandardGravity_m_s2);
  SessionManifest s;
  s.subject = "S-1";
  s.lever_arm_m = 0.22;
  s.bands = {{0, "upper-arm"}, {1, "forearm"}};
  SessionExercise x;
  x.name = "flexion-1";
  x.kincom_path = "k.txt";
  // Each band its own files (a file named twice is refused: the manifest's own check).
  fs::copy_file(fs::path(d.path()) / "e.csv", fs::path(d.path()) / "e1.csv");
  fs::copy_file(fs::path(d.path()) / "u.csv", fs::path(d.path()) / "u1.csv");
  x.emg_path = {{0, "e.csv"}, {1, "e1.csv"}};
  x.imu_path = {{0, "u.csv"}, {1, "u1.csv"}};
  x.offset_s = 1.25;
  s.exercises = {x};
  const SessionManifest r =
      read_session_manifest(d.write("session.json", session_manifest_text(s)));
  EXPECT_EQ(r.subject, "S-1");
  ASSERT_EQ(r.exercises.size(), 1u);
  EXPECT_EQ(r.exercises[0].offset_s, 1.25);
  EXPECT_EQ(fs::path(r.exercises[0].kincom_path).filename(), "k.txt");
  EXPECT_EQ(r.bands.at(1), "forearm");
}
