// axo-arm end to end through its real serial path: the simulated ESCON logger board on a
// pseudo-terminal (axo-simulate board --pty) against axo-arm --link escon:PTY (issue 13).
//
// The board's command log (every command with its arrival time) is the independent witness of
// what axo-arm put on the wire: the currents it asked for, and when it went to zero.
#include <gtest/gtest.h>
#include <pty.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "axo/arm/arm_log_format.hpp"
#include "axo/arm/e3_protocol.hpp"
#include "axo/ident/io/controller_log.hpp"
#include "support/process.hpp"

using axo::test::Child;
using axo::test::TempDir;

namespace {

const std::string kBin = AXO_TEST_BINARY_DIR "/apps/";
const std::string kPack = AXO_TEST_SOURCE_DIR "/datasets/synthetic/truth.pack.json";

struct Command {
  double t_s;
  std::string text;
  double shoulder_A, elbow_A;
};

std::vector<Command> read_commands(const std::string& path) {
  std::vector<Command> out;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    Command c;
    std::string f;
    std::getline(ss, f, ',');
    c.t_s = std::stod(f);
    std::getline(ss, c.text, ',');
    std::getline(ss, f, ',');
    c.shoulder_A = std::stod(f);
    std::getline(ss, f, ',');
    c.elbow_A = std::stod(f);
    out.push_back(c);
  }
  return out;
}

std::vector<axo::arm::ArmLogRecord> read_arm_log(const std::string& path) {
  std::vector<axo::arm::ArmLogRecord> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 't') continue;
    axo::arm::ArmLogRecord r;
    std::string err;
    EXPECT_TRUE(axo::arm::parse_arm_log_row(line, r, &err)) << err << ": " << line;
    out.push_back(r);
  }
  return out;
}

/// A board on a pty with extra options; returns its device once it is listening.
struct Board {
  TempDir& dir;
  Child child;
  std::string device;
  Board(TempDir& d, std::vector<std::string> extra)
      : dir(d), child(args(d, std::move(extra)), d.path().string(), "board") {
    device = axo::test::wait_first_line(d / "board.out");
  }
  static std::vector<std::string> args(TempDir& d, std::vector<std::string> extra) {
    std::vector<std::string> a{
        kBin + "axo-simulate", "board",       "--pty",        "--command-log",
        d / "commands.csv",    "--state-log", d / "state.csv"};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  std::vector<Command> stop() {
    child.signal(SIGTERM);
    child.wait();
    return read_commands(dir / "commands.csv");
  }
};

std::string write_trajectory(TempDir& d) {
  Child t({kBin + "axo-simulate", "trajectory", "--shoulder", "0.2", "0.6", "--elbow", "0.3", "1.3",
           "--duration", "3", "--out", d / "traj.csv"},
          d.path().string(), "traj");
  EXPECT_EQ(t.wait(), 0) << t.err();
  return d / "traj.csv";
}

}  // namespace

TEST(ArmEndToEnd, TracksATrajectoryOnTheBoardWhoseMassesAreTenPercentOff) {
  TempDir d("arm-e2e-traj");
  const std::string traj = write_trajectory(d);
  Board board(d, {"--mass-scale", "1.1", "--initial", "0.2", "0.3"});
  ASSERT_FALSE(board.device.empty()) << board.child.err();
  Child arm({kBin + "axo-arm", "--arm", kPack, "--link", "escon:" + board.device, "--trajectory",
             traj, "--log", d / "log", "--e3-log"},
            d.path().string(), "arm");
  ASSERT_EQ(arm.wait(), 0) << arm.err();
  const auto cmds = board.stop();
  const auto log = read_arm_log(d / "log/arm.log");
  ASSERT_GT(log.size(), 350u);  // 4 s at 100 Hz
  // The last tick that ran the controller: the measured posture there.
  const auto& end = log[log.size() - 2];
  std::printf("final: shoulder %.4f rad (target 0.6), elbow %.4f rad (target 1.3)\n",
              end.joint[0].theta_rad, end.joint[1].theta_rad);
  EXPECT_NEAR(end.joint[0].theta_rad, 0.6, 0.02);
  EXPECT_NEAR(end.joint[1].theta_rad, 1.3, 0.02);
  ASSERT_FALSE(cmds.empty());
  double max_s = 0, max_e = 0;
  for (const auto& c : cmds) {
    max_s = std::max(max_s, std::abs(c.shoulder_A));
    max_e = std::max(max_e, std::abs(c.elbow_A));
  }
  EXPECT_LE(max_s, 2.0);   // the shoulder driver's limit
  EXPECT_LE(max_e, 0.95);  // the elbow driver's limit
  EXPECT_GT(max_s, 0.1);   // it did drive the arm
  EXPECT_EQ(cmds.back().shoulder_A, 0.0);
  EXPECT_EQ(cmds.back().elbow_A, 0.0);
  // The controller-log reader takes axo-arm's log, and the --e3-log rows, as it takes the thesis's.
  const auto read = axo::ident::read_controller_log(d / "log/arm.log");
  EXPECT_EQ(read.size(), log.size());
  EXPECT_EQ(read.format, axo::ident::ControllerLogFormat::axo_arm);
  const auto e3 = axo::ident::read_controller_log(d / "log/arm.e3.log");
  EXPECT_EQ(e3.format, axo::ident::ControllerLogFormat::thesis);
  EXPECT_GT(e3.size(), 350u);
}

TEST(ArmEndToEnd, SilenceAtARandomMomentCommandsZeroWithinFiftyMillisecondsAndExitsTwo) {
  std::mt19937 rng(20261214);
  for (int trial = 0; trial < 2; ++trial) {
    const double at = std::uniform_real_distribution<double>(0.3, 1.5)(rng);
    TempDir d("arm-e2e-silence");
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3f", at);
    Board board(d, {"--silence-at", buf});
    ASSERT_FALSE(board.device.empty());
    Child arm({kBin + "axo-arm", "--arm", kPack, "--link", "escon:" + board.device, "--hold",
               "--log", d / "log"},
              d.path().string(), "arm");
    ASSERT_EQ(arm.wait_for(10.0), 2) << arm.err();
    EXPECT_NE(arm.err().find("stopped: silence"), std::string::npos) << arm.err();
    const auto cmds = board.stop();
    // The first command at or after the silence began must be zero on both joints, and no
    // non-zero command may follow it.
    const Command* first_zero = nullptr;
    bool nonzero_after = false;
    for (const auto& c : cmds) {
      if (c.t_s < at) continue;
      const bool zero = c.shoulder_A == 0.0 && c.elbow_A == 0.0;
      if (!first_zero && zero) first_zero = &c;
      if (first_zero && !zero) nonzero_after = true;
    }
    ASSERT_NE(first_zero, nullptr);
    std::printf("silence at %.3f s: zero current commanded %.1f ms later\n", at,
                1000 * (first_zero->t_s - at));
    EXPECT_LE(first_zero->t_s - at, 0.050);  // the watchdog is 45 ms: 5 ms to reach the wire
    EXPECT_FALSE(nonzero_after);
    EXPECT_EQ(cmds.back().shoulder_A, 0.0);
  }
}

TEST(ArmEndToEnd, GarbageAndADeadChannelAreFaults) {
  for (const std::vector<std::string>& fault :
       {std::vector<std::string>{"--garbage-at", "0.4"},
        std::vector<std::string>{"--dead-channel", "2", "--dead-at", "0.4"}}) {
    TempDir d("arm-e2e-fault");
    Board board(d, fault);
    Child arm({kBin + "axo-arm", "--arm", kPack, "--link", "escon:" + board.device, "--hold",
               "--log", d / "log"},
              d.path().string(), "arm");
    ASSERT_EQ(arm.wait_for(10.0), 2) << arm.err();
    EXPECT_NE(arm.err().find("stopped: malformed"), std::string::npos) << arm.err();
    EXPECT_NE(arm.err().find("line "), std::string::npos) << arm.err();  // names the line
    const auto cmds = board.stop();
    ASSERT_FALSE(cmds.empty());
    EXPECT_EQ(cmds.back().shoulder_A, 0.0);
    EXPECT_EQ(cmds.back().elbow_A, 0.0);
  }
}

TEST(ArmEndToEnd, SigtermCommandsZeroAndExitsZero) {
  TempDir d("arm-e2e-term");
  Board board(d, {});
  Child arm({kBin + "axo-arm", "--arm", kPack, "--link", "escon:" + board.device, "--hold", "--log",
             d / "log"},
            d.path().string(), "arm");
  std::this_thread::sleep_for(std::chrono::milliseconds(800));
  ASSERT_TRUE(arm.running()) << arm.err();
  arm.signal(SIGTERM);
  ASSERT_EQ(arm.wait_for(5.0), 0) << arm.err();
  const auto cmds = board.stop();
  ASSERT_GT(cmds.size(), 20u);
  bool held = false;  // the hold needed current against gravity
  for (const auto& c : cmds) held = held || std::abs(c.shoulder_A) > 0.05;
  EXPECT_TRUE(held);
  EXPECT_EQ(cmds.back().shoulder_A, 0.0);
  EXPECT_EQ(cmds.back().elbow_A, 0.0);
  EXPECT_NE(axo::test::slurp(d / "log/arm.log").find("# stop: interrupted"), std::string::npos);
}

TEST(ArmEndToEnd, AnUnsignedPackWithTrustIsRefusedAndNothingMoves) {
  TempDir d("arm-e2e-trust");
  Child keygen({kBin + "axo-pack", "keygen", "--out", d / "lab.key"}, d.path().string(), "keygen");
  ASSERT_EQ(keygen.wait(), 0) << keygen.err();
  Board board(d, {});
  Child arm({kBin + "axo-arm", "--arm", kPack, "--trust", d / "lab.key.pub", "--link",
             "escon:" + board.device, "--hold", "--log", d / "log"},
            d.path().string(), "arm");
  ASSERT_EQ(arm.wait_for(10.0), 1) << arm.err();
  EXPECT_NE(arm.err().find("field 'signature'"), std::string::npos) << arm.err();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const auto cmds = board.stop();
  for (const auto& c : cmds) {
    EXPECT_EQ(c.shoulder_A, 0.0) << c.text;
    EXPECT_EQ(c.elbow_A, 0.0) << c.text;
  }
}

TEST(ArmEndToEnd, SighupWithADamagedPackKeepsTheRunningOne) {
  TempDir d("arm-e2e-hup");
  const std::string pack = d / "arm.pack.json";
  std::filesystem::copy_file(kPack, pack);
  Board board(d, {});
  Child arm({kBin + "axo-arm", "--arm", pack, "--link", "escon:" + board.device, "--hold", "--log",
             d / "log"},
            d.path().string(), "arm");
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  ASSERT_TRUE(arm.running()) << arm.err();
  // Damage it: one value changed, checksum left as it was.
  std::string text = axo::test::slurp(pack);
  const auto at = text.find("\"gear_ratio\": 50.0");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 18, "\"gear_ratio\": 51.0");
  std::ofstream(pack) << text;
  arm.signal(SIGHUP);
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  ASSERT_TRUE(arm.running()) << arm.err();  // the old pack runs on
  // A good pack again: the next SIGHUP takes it.
  std::filesystem::copy_file(kPack, pack, std::filesystem::copy_options::overwrite_existing);
  arm.signal(SIGHUP);
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  arm.signal(SIGTERM);
  ASSERT_EQ(arm.wait_for(5.0), 0) << arm.err();
  const std::string err = arm.err();
  EXPECT_NE(err.find("reload refused, the running packs stay"), std::string::npos) << err;
  EXPECT_NE(err.find("field 'checksum'"), std::string::npos) << err;
  EXPECT_NE(err.find("reloads 1 (1 refused)"), std::string::npos) << err;
  const std::string log = axo::test::slurp(d / "log/arm.log");
  EXPECT_NE(log.find("# reload refused"), std::string::npos);
  // It kept holding after the refused reload: non-zero commands until the SIGTERM.
  const auto cmds = board.stop();
  ASSERT_GT(cmds.size(), 100u);
  EXPECT_GT(std::abs(cmds[cmds.size() - 5].shoulder_A), 0.05);
  EXPECT_EQ(cmds.back().shoulder_A, 0.0);
}

TEST(ArmEndToEnd, TheE3LinkSendsReferencesToTheRealTimeCoreAndStopsIt) {
  // A stand-in for the thesis's real-time core on a pty: answers each `M` with a measurement
  // (FORMATS.md section 2) and records everything it is sent.
  int master = -1, slave = -1;
  char name[128];
  ASSERT_EQ(::openpty(&master, &slave, name, nullptr, nullptr), 0);
  ::close(slave);
  std::atomic<bool> stop{false};
  std::string received;
  std::thread core([&] {
    ::fcntl(master, F_SETFL, ::fcntl(master, F_GETFL) | O_NONBLOCK);
    long ms = 1000;
    while (!stop) {
      char buf[256];
      const ssize_t n = ::read(master, buf, sizeof buf);
      if (n <= 0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        continue;
      }
      for (ssize_t i = 0; i < n; ++i) {
        received += buf[i];
        if (buf[i] == 'M') {  // R lines hold only digits, commas, '-' and E
          axo::arm::E3Measurement m;
          m.time_ms = (ms += 10);
          m.joint[0] = {0, 0.5, 0, 0, 0.5, 0, 0.3, 60, 1};
          m.joint[1] = {1, 1.0, 0, 0, 1.0, 0, 0.1, 40, 1};
          const std::string line = "$," + axo::arm::encode_e3_row(m) + "\r\n";
          if (::write(master, line.data(), line.size()) < 0) break;
        }
      }
    }
  });
  TempDir d("arm-e2e-e3");
  Child arm({kBin + "axo-arm", "--arm", kPack, "--link", std::string("e3:") + name, "--hold",
             "--duration", "0.5", "--log", d / "log"},
            d.path().string(), "arm");
  const int code = arm.wait_for(10.0);
  stop = true;
  core.join();
  ::close(master);
  ASSERT_EQ(code, 0) << arm.err();
  EXPECT_NE(arm.err().find("the arm pack's parameters cannot reach that core"), std::string::npos)
      << arm.err();
  // References held at the posture the core reported: 0.50 and 1.00 rad, zero velocity.
  const auto refs =
      std::count_if(received.begin(), received.end(), [](char c) { return c == 'E'; });
  EXPECT_GT(refs, 30);
  EXPECT_NE(received.find("R050,100,000,000,E"), std::string::npos) << received.substr(0, 200);
  ASSERT_FALSE(received.empty());
  EXPECT_EQ(received.back(), 'S');  // the drivers stopped last
}

TEST(ArmEndToEnd, AdmittanceFollowsARecordedWearersEmgFromStdin) {
  // The bundled wearer's first flexion exercise, replayed at its own pace into axo-arm's stdin
  // (band-prefixed rows, as a Myo bridge streams them): once the flexors fire, the estimated
  // torque rises and the admittance lifts the forearm.
  TempDir d("arm-e2e-emg");
  Board board(d, {"--initial", "0.0", "0.3"});
  const std::string w = AXO_TEST_SOURCE_DIR "/datasets/synthetic/wearer/";
  const std::string cmd = kBin + "axo-simulate emg-replay --emg " + w +
                          "flexion-1_emg0.csv --emg " + w + "flexion-1_emg1.csv | " + kBin +
                          "axo-arm --arm " + kPack + " --muscle " + w +
                          "truth.pack.json --link escon:" + board.device +
                          " --admittance --emg - --duration 1.0 --log " + (d / "log");
  Child arm({"/bin/sh", "-c", cmd}, d.path().string(), "arm");
  ASSERT_EQ(arm.wait_for(20.0), 0) << arm.err();
  board.stop();
  const auto log = read_arm_log(d / "log/arm.log");
  ASSERT_GT(log.size(), 90u);
  double peak_torque = 0;
  bool stale_late = false;
  for (const auto& r : log) {
    peak_torque = std::max(peak_torque, r.human_torque_Nm);
    if (r.t_s > 0.3 && r.enabled) stale_late = stale_late || r.stale_emg;
  }
  const double lift = log[log.size() - 2].joint[1].theta_rad - log.front().joint[1].theta_rad;
  std::printf("peak estimated wearer torque %.2f N m, elbow lifted %.3f rad\n", peak_torque, lift);
  EXPECT_GT(peak_torque, 0.5);
  EXPECT_FALSE(stale_late);
  EXPECT_GT(lift, 0.05);
}
