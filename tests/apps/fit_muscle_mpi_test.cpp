// axo-fit-muscle under `mpirun`: the starts spread over the processes of a job give the
// single process's pack, checksum included, whatever the process count; a job stopped midway
// (SIGTERM to mpirun, as Slurm's scancel sends, or a rank killed outright) keeps its finished
// starts, one file per start, and the rerun, under another process count, resumes to the same
// pack. Built only with Open MPI (the single-process path does not need it).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "axo/ident/io/pack_file.hpp"
#include "support/golden.hpp"
#include "support/process.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kWearer = (axo::test::source_dir() / "datasets/synthetic/wearer").string();
// Short calibrations make poor packs (formats.md#pack-quality): these tests are about the
// calibration's mechanics, so they accept them.
const std::string kTool = std::string(AXO_TEST_BINARY_DIR) + "/apps/axo-fit-muscle --accept-poor";
// The pack's creation time fixed (so checksums compare); as root, Open MPI wants both of the
// others. --oversubscribe lets a test ask for more ranks than cores.
const std::string kEnv =
    "SOURCE_DATE_EPOCH=1700000000 OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ";
const std::string kMpirun = kEnv + AXO_TEST_MPIEXEC + " --oversubscribe -n ";

/// The calibration command.
std::string calibration(const std::string& out, int starts) {
  return kTool + " --session " + kWearer + "/session.json --starts " + std::to_string(starts) +
         " --evaluations 300 --polish-iterations 5 --seed 13 --threads 1 --out " + out;
}

std::string checksum(const std::string& pack) {
  return axo::ident::read_pack_file(pack)["checksum"].get<std::string>();
}

std::size_t start_files(const fs::path& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) return 0;
  std::size_t n = 0;
  for (const auto& f : fs::directory_iterator(folder))
    if (f.path().filename().string().rfind("start-", 0) == 0) ++n;
  return n;
}

/// Starts `command` in its own process group; returns the shell's pid (= the group).
pid_t spawn(const std::string& command) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    ::execl("/bin/sh", "sh", "-c", ("exec env " + command + " >/dev/null 2>&1").c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::setpgid(pid, pid);
  return pid;
}

/// Waits up to 60 s for the first finished start's file.
bool wait_for_a_start(const fs::path& folder, pid_t pid) {
  for (int i = 0; i < 1200; ++i) {
    if (start_files(folder) > 0) return true;
    if (::waitpid(pid, nullptr, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

}  // namespace

TEST(FitMuscleMpi, TwoAndThreeProcessesWriteTheSingleProcessPack) {
  axo::test::TempDir t;
  const std::string out = t / "pack.json";  // one path: it is part of the recorded command
  auto single = axo::test::run_command(kEnv + calibration(out, 4));
  ASSERT_EQ(single.status, 0) << single.output;
  const std::string want = checksum(out);
  for (int ranks : {2, 3}) {
    fs::remove(out);
    const auto job =
        axo::test::run_command(kMpirun + std::to_string(ranks) + " " + calibration(out, 4));
    ASSERT_EQ(job.status, 0) << job.output;
    EXPECT_NE(job.output.find("4 starts over " + std::to_string(ranks) + " processes"),
              std::string::npos)
        << job.output;
    EXPECT_EQ(checksum(out), want) << ranks << " processes";
    // Said once (rank 0), and no checkpoint left behind.
    EXPECT_EQ(job.output.find("wrote"), job.output.rfind("wrote")) << job.output;
    EXPECT_FALSE(fs::exists(out + ".checkpoints"));
  }
}

TEST(FitMuscleMpi, AStoppedOrKilledJobResumesToTheSamePack) {
  axo::test::TempDir t;
  const std::string out = t / "pack.json";
  const fs::path folder = out + ".checkpoints";
  ASSERT_EQ(axo::test::run_command(kEnv + calibration(out, 16)).status, 0);
  const std::string want = checksum(out);
  fs::remove(out);
  // 1. SIGTERM to mpirun once a start has finished: every rank stops, no pack, starts kept.
  {
    const pid_t pid = spawn(kMpirun + "2 " + calibration(out, 16));
    ASSERT_TRUE(wait_for_a_start(folder, pid)) << "no start finished";
    ::kill(pid, SIGTERM);
    int status = 0;
    ::waitpid(pid, &status, 0);
    EXPECT_FALSE(fs::exists(out)) << "a stopped job wrote a pack";
  }
  const std::size_t kept = start_files(folder);
  std::printf("after SIGTERM: %zu start files\n", kept);
  ASSERT_GE(kept, 1u);
  // 2. A rank killed outright (SIGKILL, no chance to save): mpirun ends the job.
  {
    const pid_t pid = spawn(kMpirun + "2 " + calibration(out, 16));
    for (int i = 0; i < 1200 && start_files(folder) <= kept; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(25));
    axo::test::run_command("pkill -KILL -f -- '^" + kTool + " .*" + out + "'");
    int status = 0;
    ::waitpid(pid, &status, 0);
    if (fs::exists(out)) GTEST_SKIP() << "the job finished before the kill";
  }
  // 3. The rerun, on three processes, reads the finished starts back and ends at the same pack.
  const auto rerun = axo::test::run_command(kMpirun + "3 " + calibration(out, 16));
  ASSERT_EQ(rerun.status, 0) << rerun.output;
  EXPECT_NE(rerun.output.find("resumed: "), std::string::npos) << rerun.output;
  EXPECT_EQ(checksum(out), want);
  EXPECT_FALSE(fs::exists(folder));
}
