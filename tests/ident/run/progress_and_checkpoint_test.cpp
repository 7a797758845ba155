// The pieces of stopping and resuming below the command line: the progress line (what it shows, how
// often in each mode), a checkpoint identity's differences in words, and the stop flag ending a
// calibration within one generation with its finished starts kept.
#include <gtest/gtest.h>

#include <cstdio>
#include <thread>

#include "axo/ident/muscle/muscle_calibration_run.hpp"
#include "axo/ident/run/interrupt.hpp"
#include "axo/ident/run/progress_meter.hpp"
#include "support/golden.hpp"

using namespace axo::ident;

namespace {

/// Runs f with a memory stream as the meter's output; returns what was written.
template <class F>
std::string captured(F&& f) {
  char* buf = nullptr;
  std::size_t size = 0;
  std::FILE* out = ::open_memstream(&buf, &size);
  f(out);
  std::fclose(out);
  std::string s(buf, size);
  std::free(buf);
  return s;
}

nlohmann::json identity(std::uint64_t seed, const std::string& kincom_hash) {
  CalibrationRunSettings s = default_calibration_settings("cmaes-lm", "2-muscle");
  s.seed = seed;
  return calibration_identity(s, "2-muscle", false, {{"alignment", {{"max_lag_s", 5}}}},
                              {{"s/session.json", "aa"}, {"s/k.txt", kincom_hash}});
}

}  // namespace

TEST(ProgressMeter, ShowsDoneOfBudgetStatusRateElapsedAndTimeLeft) {
  ProgressMeter m("start 1/1, CMA-ES", 5000, "evaluations", ProgressMode::quiet);
  const std::string line = m.line(1000, "best objective 6.3 N^2 m^2");
  EXPECT_EQ(line.rfind("start 1/1, CMA-ES: 1000/5000 evaluations ( 20%), best objective 6.3 N^2 "
                       "m^2, ",
                       0),
            0u)
      << line;
  EXPECT_NE(line.find(" evaluations/s, "), std::string::npos) << line;
  EXPECT_NE(line.find(" elapsed, ~"), std::string::npos) << line;
  EXPECT_NE(line.find(" left"), std::string::npos) << line;
  EXPECT_THROW(ProgressMeter("x", 0, "u", ProgressMode::quiet), std::invalid_argument);
  // A total that turned out smaller: the same work is a larger part of it.
  ProgressMeter lm("start 1/1, LM polish", 200, "iterations", ProgressMode::quiet);
  EXPECT_EQ(lm.line(30, "").rfind("start 1/1, LM polish: 30/200 iterations ( 15%)", 0), 0u);
  lm.set_budget(100);
  EXPECT_EQ(lm.line(30, "").rfind("start 1/1, LM polish: 30/100 iterations ( 30%)", 0), 0u)
      << lm.line(30, "");
  EXPECT_THROW(lm.set_budget(0), std::invalid_argument);
}

TEST(ProgressMeter, QuietWritesNothingAndATerminalEndsItsLine) {
  EXPECT_EQ(captured([](std::FILE* out) {
              ProgressMeter m("t", 10, "steps", ProgressMode::quiet, out);
              for (int k = 1; k <= 10; ++k) m.update(k, "");
            }),
            "");
  const std::string tty = captured([](std::FILE* out) {
    ProgressMeter m("t", 10, "steps", ProgressMode::terminal, out);
    m.update(1, "s");
  });
  EXPECT_EQ(tty.rfind("\r\033[Kt: 1/10 steps ( 10%), s, ", 0), 0u) << tty;
  EXPECT_EQ(tty.back(), '\n');
}

TEST(ProgressMeter, PlainModeWritesAtMostOneLineATenthAndNoneForShortWork) {
  const std::string fast = captured([](std::FILE* out) {
    ProgressMeter m("t", 100, "steps", ProgressMode::plain, out);
    for (int k = 1; k <= 100; ++k) m.update(k, "");
  });
  EXPECT_EQ(fast, "") << "work of well under a second leaves only the caller's summary";
  const std::string slow = captured([](std::FILE* out) {
    ProgressMeter m("t", 4, "steps", ProgressMode::plain, out);
    for (int k = 1; k <= 4; ++k) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1050));
      m.update(k, "");
    }
  });
  EXPECT_EQ(std::count(slow.begin(), slow.end(), '\n'), 4) << slow;
  EXPECT_EQ(slow.find('\r'), std::string::npos) << "no terminal codes in a log";
}

TEST(CheckpointIdentity, NamesEveryChangeInWords) {
  EXPECT_TRUE(identity_differences(identity(1, "bb"), identity(1, "bb")).empty());
  const auto d = identity_differences(identity(1, "bb"), identity(2, "cc"));
  ASSERT_EQ(d.size(), 2u);
  EXPECT_EQ(d[0],
            "input file s/k.txt changed since the checkpoint (its SHA-256 differs from that of "
            "s/k.txt then)");
  EXPECT_EQ(d[1], "optimizer setting 'seed': 1 in the checkpoint, 2 now");
  auto other = identity(1, "bb");
  other["configuration"]["alignment"]["max_lag_s"] = 3;
  other["tool_version"] = "9.9.9";
  other["inputs"].push_back({{"path", "s/new.txt"}, {"sha256", "dd"}});
  const auto e = identity_differences(identity(1, "bb"), other);
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0], "input file s/new.txt was not an input of the checkpointed run");
  EXPECT_EQ(e[1].rfind("the tool's version: ", 0), 0u) << e[1];
  EXPECT_EQ(e[2],
            "the configuration (configs/fit-muscle.json merged with --config) differs at "
            "/alignment/max_lag_s");
}

TEST(CheckpointIdentity, TheSameContentUnderOtherPathsIsTheSameCalibration) {
  CalibrationRunSettings s = default_calibration_settings("cmaes-lm", "2-muscle");
  const auto here =
      calibration_identity(s, "2-muscle", false, {}, {{"s/session.json", "aa"}, {"s/k.txt", "bb"}});
  const auto copied = calibration_identity(
      s, "2-muscle", false, {}, {{"/elsewhere/copy/session.json", "aa"}, {"../copy/k.txt", "bb"}});
  EXPECT_TRUE(identity_differences(here, copied).empty());
  // The same files in another order are another calibration (the order is the manifest's).
  const auto swapped =
      calibration_identity(s, "2-muscle", false, {}, {{"s/k.txt", "bb"}, {"s/session.json", "aa"}});
  EXPECT_EQ(identity_differences(here, swapped).size(), 2u);
}

TEST(CheckpointIdentity, ThreadsAreNotPartOfIt) {
  CalibrationRunSettings a = default_calibration_settings("cmaes-lm", "2-muscle");
  CalibrationRunSettings b = a;
  b.threads = a.threads + 3;
  EXPECT_EQ(calibration_identity(a, "2-muscle", false, {}, {}),
            calibration_identity(b, "2-muscle", false, {}, {}));
}

TEST(StopFlag, EndsACalibrationWithinOneGenerationKeepingFinishedStarts) {
  const std::string manifest =
      (axo::test::source_dir() / "datasets/synthetic/wearer/session.json").string();
  const CalibrationData data = load_calibration_data(manifest, thesis_muscle_model("2-muscle"));
  const ReferenceMuscleObjective problem(data);
  CalibrationRunSettings s = default_calibration_settings("cmaes-lm", "2-muscle");
  s.starts = 3;
  s.cmaes.max_evaluations = 400;
  s.polish_iterations = 2;
  std::atomic<bool> stop{false};
  // Finish the first start, then ask to stop during the second's CMA-ES.
  CalibrationRunSettings first = s;
  first.starts = 1;
  const CalibrationRun one = run_calibration(problem, first, {}, stop);
  ASSERT_EQ(one.starts.size(), 1u);
  CalibrationCheckpoint resume{"", nlohmann::json::object(), one.starts, nullptr};
  int calls = 0, generations_after_stop = 0;
  s.on_generation = [&](double) {
    if (stop) ++generations_after_stop;
    if (++calls == 3) stop = true;
  };
  const CalibrationRun run = run_calibration(problem, s, resume, stop);
  EXPECT_TRUE(run.interrupted);
  EXPECT_EQ(run.starts.size(), 1u) << "the start under way is dropped, the finished one kept";
  EXPECT_EQ(run.resumed_from, 1);
  EXPECT_EQ(generations_after_stop, 0) << "no generation ran after the one that saw the flag";
}
