// axo-arm end to end through its real serial path: the simulated ESCON logger board on a
// pseudo-terminal (axo-simulate board --pty, behaving as the lab's firmware: a reset and a boot
// banner when the port is opened, no measurement before the first command, one sample per
// command) against axo-arm --link escon:PTY.
//
// The board's command log (every command with its arrival time, as the firmware reads it) is the
// independent witness of what axo-arm put on the wire: the currents it asked for, the drivers'
// enable digits, and when it disabled them.
#include <gtest/gtest.h>
#include <pty.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

#include "axo/arm/arm_log_format.hpp"
#include "axo/arm/arm_signals.hpp"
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
  int shoulder_on, elbow_on, applied;
  double monotonic_s;  ///< arrival on CLOCK_MONOTONIC (the test's steady_clock)
  bool disabling() const { return text == "$0000000000"; }
};

std::vector<Command> read_commands(const std::string& path) {
  std::vector<Command> out;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    auto field = [&] {
      std::string f;
      std::getline(ss, f, ',');
      return f;
    };
    Command c;
    c.t_s = std::stod(field());
    c.text = field();
    c.shoulder_A = std::stod(field());
    c.elbow_A = std::stod(field());
    c.shoulder_on = std::stoi(field());
    c.elbow_on = std::stoi(field());
    c.applied = std::stoi(field());
    c.monotonic_s = std::stod(field());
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
  // The start: the board's banner skipped and said; the first command on the wire disables both
  // drivers, and so does every one until the board answered.
  const std::string text = axo::test::slurp(d / "log/arm.log");
  EXPECT_NE(text.find("# board: skipped before its first measurement: line 1: 'Scheduler running'"),
            std::string::npos);
  EXPECT_TRUE(cmds.front().disabling()) << cmds.front().text;
  for (const auto& c : cmds) {
    if (c.t_s > 0) break;
    EXPECT_TRUE(c.disabling()) << c.t_s << " " << c.text;
  }
  // While running both drivers are enabled; the last command disables both.
  std::size_t enabled = 0;
  for (const auto& c : cmds) enabled += c.shoulder_on == 1 && c.elbow_on == 1;
  EXPECT_GT(enabled, 350u);
  EXPECT_TRUE(cmds.back().disabling()) << cmds.back().text;
  // The log records the enable digits of every command: 1 on every tick, 0 on the stop row.
  for (std::size_t k = 0; k + 1 < log.size(); ++k) {
    EXPECT_EQ(log[k].joint[0].on, 1) << k;
    EXPECT_EQ(log[k].joint[1].on, 1) << k;
  }
  EXPECT_EQ(log.back().joint[0].on, 0);
  EXPECT_EQ(log.back().joint[1].on, 0);
  // The loop ran at the board's 100 Hz: one tick per sample, as the exit summary says.
  std::printf("%s", arm.err().c_str());
  const auto at = arm.err().find("loop rate ");
  ASSERT_NE(at, std::string::npos);
  EXPECT_NEAR(std::stod(arm.err().substr(at + 10)), 100.0, 2.0);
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
      const bool zero = c.disabling();
      if (!first_zero && zero) first_zero = &c;
      if (first_zero && !zero) nonzero_after = true;
    }
    ASSERT_NE(first_zero, nullptr);
    std::printf("silence at %.3f s: drivers disabled %.1f ms later\n", at,
                1000 * (first_zero->t_s - at));
    EXPECT_LE(first_zero->t_s - at, 0.050);  // the watchdog is 45 ms: 5 ms to reach the wire
    EXPECT_FALSE(nonzero_after);
    EXPECT_TRUE(cmds.back().disabling());
  }
}

TEST(ArmEndToEnd, GarbageAndADeadChannelAreFaults) {
  // Garbage is named by its line. A dead channel leaves a sample without its second block: the
  // board's answer never completes, so on this board it is silence after the last command.
  struct Case {
    std::vector<std::string> fault;
    std::string stopped;
  };
  for (const Case& c : {Case{{"--garbage-at", "0.4"}, "stopped: malformed"},
                        Case{{"--dead-channel", "2", "--dead-at", "0.4"}, "stopped: silence"}}) {
    TempDir d("arm-e2e-fault");
    Board board(d, c.fault);
    Child arm({kBin + "axo-arm", "--arm", kPack, "--link", "escon:" + board.device, "--hold",
               "--log", d / "log"},
              d.path().string(), "arm");
    ASSERT_EQ(arm.wait_for(10.0), 2) << arm.err();
    EXPECT_NE(arm.err().find(c.stopped), std::string::npos) << arm.err();
    if (c.stopped == "stopped: malformed") {
      EXPECT_NE(arm.err().find("line "), std::string::npos) << arm.err();  // names the line
    }
    const auto cmds = board.stop();
    ASSERT_FALSE(cmds.empty());
    EXPECT_TRUE(cmds.back().disabling()) << cmds.back().text;
  }
}

TEST(ArmEndToEnd, SigtermCommandsZeroAndExitsZero) {
  TempDir d("arm-e2e-term");
  Board board(d, {});
  Child arm({kBin + "axo-arm", "--arm", kPack, "--link", "escon:" + board.device, "--hold", "--log",
             d / "log"},
            d.path().string(), "arm");
  std::this_thread::sleep_for(std::chrono::milliseconds(1800));  // 1 s of the board's boot
  ASSERT_TRUE(arm.running()) << arm.err();
  arm.signal(SIGTERM);
  ASSERT_EQ(arm.wait_for(5.0), 0) << arm.err();
  const auto cmds = board.stop();
  ASSERT_GT(cmds.size(), 20u);
  bool held = false;  // the hold needed current against gravity
  for (const auto& c : cmds) held = held || std::abs(c.shoulder_A) > 0.05;
  EXPECT_TRUE(held);
  EXPECT_TRUE(cmds.back().disabling()) << cmds.back().text;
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
  ASSERT_FALSE(cmds.empty());  // the board was told to keep its drivers off
  for (const auto& c : cmds) EXPECT_TRUE(c.disabling()) << c.text;
}

TEST(ArmEndToEnd, SighupWithADamagedPackKeepsTheRunningOne) {
  TempDir d("arm-e2e-hup");
  const std::string pack = d / "arm.pack.json";
  std::filesystem::copy_file(kPack, pack);
  Board board(d, {});
  Child arm({kBin + "axo-arm", "--arm", pack, "--link", "escon:" + board.device, "--hold", "--log",
             d / "log"},
            d.path().string(), "arm");
  std::this_thread::sleep_for(std::chrono::milliseconds(1600));  // 1 s of the board's boot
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
  const auto last_enabled =
      std::find_if(cmds.rbegin(), cmds.rend(), [](const Command& c) { return !c.disabling(); });
  ASSERT_NE(last_enabled, cmds.rend());
  EXPECT_GT(std::abs(last_enabled->shoulder_A), 0.05);
  EXPECT_TRUE(cmds.back().disabling()) << cmds.back().text;
}

TEST(ArmEndToEnd, SigtermWhileTheBoardBootsActsAtOnceAndNothingWasEnabled) {
  // A board that takes 3 s to boot: SIGTERM 1 s in, while axo-arm waits for the first sample.
  TempDir d("arm-e2e-boot-term");
  Board board(d, {"--boot-s", "3"});
  Child arm({kBin + "axo-arm", "--arm", kPack, "--link", "escon:" + board.device, "--hold", "--log",
             d / "log"},
            d.path().string(), "arm");
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  ASSERT_TRUE(arm.running()) << arm.err();
  const auto t0 = std::chrono::steady_clock::now();
  arm.signal(SIGTERM);
  ASSERT_EQ(arm.wait_for(5.0), 0) << arm.err();
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("SIGTERM during the boot: axo-arm exited %.1f ms later\n", 1000 * took);
  EXPECT_LT(took, 0.25);  // the stop request itself is seen within the wait's 20 ms slice
  EXPECT_NE(axo::test::slurp(d / "log/arm.log").find("# stop: interrupted"), std::string::npos);
  const auto cmds = board.stop();
  ASSERT_FALSE(cmds.empty());
  for (const auto& c : cmds) EXPECT_TRUE(c.disabling()) << c.text;
}

double monotonic_now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

TEST(ArmEndToEnd, EverySignalThatEndsTheControlProcessIsFollowedByTheDisablingCommand) {
  // Mid-trajectory, every signal axo-arm answers as fatal (the handlers' own list: one the list
  // gains is tested without touching this test), and SIGKILL, sent to the control process (the
  // child the supervisor names): the disabling command is on the wire within 50 ms, nothing
  // enabled after it, and axo-arm exits 2.
  std::size_t n = 0;
  const int* fatal = axo::arm::arm_fatal_signals(n);
  std::vector<int> signals(fatal, fatal + n);
  signals.push_back(SIGKILL);
  ASSERT_GE(signals.size(), 19u);  // 13 asynchronous, 5 synchronous, SIGKILL
  TempDir t("arm-e2e-signals-traj");
  const std::string traj = write_trajectory(t);
  for (const int sig : signals) {
    struct {
      int sig;
      const char* name;
    } c{sig, ::sigabbrev_np(sig)};
    TempDir d("arm-e2e-signal");
    Board board(d, {"--boot-s", "0.3", "--initial", "0.2", "0.3"});
    Child arm({kBin + "axo-arm", "--arm", kPack, "--link", "escon:" + board.device, "--trajectory",
               traj, "--log", d / "log"},
              d.path().string(), "arm");
    std::this_thread::sleep_for(std::chrono::milliseconds(1300));  // 1 s into the trajectory
    ASSERT_TRUE(arm.running()) << c.name << ": " << arm.err();
    const std::string err = arm.err();
    const auto at = err.find("control process pid ");
    ASSERT_NE(at, std::string::npos) << err;
    const pid_t control = static_cast<pid_t>(std::stol(err.substr(at + 20)));
    ASSERT_NE(control, arm.pid());
    const double sent = monotonic_now_s();
    ASSERT_EQ(::kill(control, c.sig), 0) << c.name;
    ASSERT_EQ(arm.wait_for(10.0), 2) << c.name << ": " << arm.err();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const auto cmds = board.stop();
    const Command* first_off = nullptr;
    bool enabled_after = false, enabled_before = false;
    for (const auto& k : cmds) {
      if (k.monotonic_s < sent) {
        enabled_before = enabled_before || k.shoulder_on == 1;
        continue;
      }
      if (!first_off && k.disabling()) first_off = &k;
      if (first_off && !k.disabling()) enabled_after = true;
    }
    EXPECT_TRUE(enabled_before) << c.name;  // it was driving the arm when the signal came
    ASSERT_NE(first_off, nullptr) << c.name;
    std::printf("SIG%s to the control process: drivers disabled %.2f ms later\n", c.name,
                1000 * (first_off->monotonic_s - sent));
    EXPECT_LE(first_off->monotonic_s - sent, 0.050) << c.name;
    EXPECT_FALSE(enabled_after) << c.name;
    EXPECT_TRUE(cmds.back().disabling()) << c.name;
  }
}

TEST(ArmEndToEnd, ASecondControllerOnTheSameBoardIsRefusedAndSendsNothing) {
  TempDir d("arm-e2e-two");
  Board board(d, {});
  Child first({kBin + "axo-arm", "--arm", kPack, "--link", "escon:" + board.device, "--hold",
               "--duration", "2.5", "--log", d / "log1"},
              d.path().string(), "arm1");
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));  // past the board's boot
  ASSERT_TRUE(first.running()) << first.err();
  const std::string traj = write_trajectory(d);
  Child second({kBin + "axo-arm", "--arm", kPack, "--link", "escon:" + board.device, "--trajectory",
                traj, "--log", d / "log2"},
               d.path().string(), "arm2");
  ASSERT_EQ(second.wait_for(5.0), 1) << second.err();
  EXPECT_NE(second.err().find(board.device + ": in use by another controller (pid "),
            std::string::npos)
      << second.err();
  EXPECT_NE(second.err().find("axo-arm)"), std::string::npos) << second.err();
  ASSERT_EQ(first.wait_for(5.0), 0) << first.err();
  const std::string first_err = first.err();
  EXPECT_NE(first_err.find("stopped: finished"), std::string::npos) << first_err;
  const auto cmds = board.stop();
  EXPECT_TRUE(cmds.back().disabling());
  // The second never opened the port for use: no reset (its flush) beyond the power-up and the
  // first controller's open.
  EXPECT_NE(board.child.err().find(" 2 resets;"), std::string::npos) << board.child.err();
}

TEST(ArmEndToEnd, AnExistingLogFolderAndAZeroDurationAreRefusedBeforeAnythingStarts) {
  TempDir d("arm-e2e-refuse");
  std::filesystem::create_directories(d / "old");
  d.write("old/arm.log", "a previous run\n");
  Child arm({kBin + "axo-arm", "--arm", kPack, "--link", "sim", "--hold", "--duration", "0.1",
             "--log", d / "old"},
            d.path().string(), "arm");
  ASSERT_EQ(arm.wait_for(10.0), 1) << arm.err();
  EXPECT_NE(arm.err().find("old: exists; nothing was started"), std::string::npos) << arm.err();
  EXPECT_EQ(axo::test::slurp(d / "old/arm.log"), "a previous run\n");
  Child again({kBin + "axo-arm", "--arm", kPack, "--link", "sim", "--hold", "--duration", "0.1",
               "--sim-unpaced", "--log", d / "old", "--overwrite"},
              d.path().string(), "again");
  ASSERT_EQ(again.wait_for(10.0), 0) << again.err();
  EXPECT_NE(axo::test::slurp(d / "old/arm.log").find("# axo-arm-log 2"), std::string::npos);
  Child zero({kBin + "axo-arm", "--arm", kPack, "--link", "sim", "--hold", "--duration", "0",
              "--log", d / "new"},
             d.path().string(), "zero");
  ASSERT_EQ(zero.wait_for(10.0), 1) << zero.err();
  EXPECT_NE(zero.err().find("--duration"), std::string::npos) << zero.err();
  EXPECT_FALSE(std::filesystem::exists(d / "new"));
}

TEST(ArmEndToEnd, TrajectoriesThatLeaveTheLimitsWhenPlayedAreRefusedBeforeAnythingMoves) {
  // A step between close waypoints (every waypoint in range, at the measured posture) and a move
  // too fast for the arm: both refused, exit 1, naming the time and the joint, with only the
  // disabling command on the wire. The step is refused with the spline as well.
  TempDir d("arm-e2e-traj-refused");
  const std::string step = d.write("step.csv",
                                   "time_s,shoulder_rad,elbow_rad\n0,0.2,0.3\n0.5,0.2,0.3\n"
                                   "0.51,0.2,2.0\n3,0.2,2.0\n");
  Child fast_traj({kBin + "axo-simulate", "trajectory", "--shoulder", "0.2", "0.2", "--elbow",
                   "0.3", "2.617", "--duration", "0.2", "--out", d / "fast.csv"},
                  d.path().string(), "fast");
  ASSERT_EQ(fast_traj.wait(), 0) << fast_traj.err();
  int run = 0;
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{"--trajectory", step},
        std::vector<std::string>{"--trajectory", step, "--interpolation", "spline"},
        std::vector<std::string>{"--trajectory", d / "fast.csv"}}) {
    TempDir b("arm-e2e-traj-refused-board");
    Board board(b, {"--boot-s", "0.3"});
    std::vector<std::string> args{kBin + "axo-arm",        "--arm", kPack,    "--link",
                                  "escon:" + board.device, "--log", b / "log"};
    args.insert(args.end(), extra.begin(), extra.end());
    Child arm(args, b.path().string(), "arm" + std::to_string(run++));
    ASSERT_EQ(arm.wait_for(10.0), 1) << arm.err();
    EXPECT_NE(arm.err().find("s the elbow's reference "), std::string::npos) << arm.err();
    EXPECT_NE(arm.err().find("before anything moved"), std::string::npos) << arm.err();
    std::this_thread::sleep_for(std::chrono::milliseconds(400));  // past the board's boot
    const auto cmds = board.stop();
    for (const auto& c : cmds) EXPECT_TRUE(c.disabling()) << c.text;
  }
}

TEST(ArmEndToEnd, TheIdealisedBoardIsStillServed) {
  // The board kept for comparison: samples every 10 ms from the start, whatever is sent.
  TempDir d("arm-e2e-timer");
  Board board(d, {"--pacing", "timer"});
  Child arm({kBin + "axo-arm", "--arm", kPack, "--link", "escon:" + board.device, "--hold",
             "--duration", "0.5", "--log", d / "log"},
            d.path().string(), "arm");
  ASSERT_EQ(arm.wait_for(10.0), 0) << arm.err();
  const auto cmds = board.stop();
  ASSERT_GT(cmds.size(), 40u);
  EXPECT_TRUE(cmds.back().disabling());
}

TEST(ArmEndToEnd, TheE3LinkSendsReferencesToTheRealTimeCoreAndStopsIt) {
  // A stand-in for the thesis's real-time core on a pty: answers each `M` with a measurement
  // (docs/reference/formats.md#controller-logs) and records everything it is sent.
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
