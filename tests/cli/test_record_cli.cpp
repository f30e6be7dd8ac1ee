// Episode recording end to end through the crisp binary in simulation (--fast): crisp record
// and the --record-episodes option of crisp run and crisp teleop, the file read back with
// h5py, and the errors for bad options and an unwritable folder.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "crisp/sanitizer_build.hpp"
#include "record_test_support.hpp"

namespace crisp {
namespace {

using nlohmann::json;

struct CrispRun {
  int exit_code;
  std::string out, err;
};

CrispRun crisp(const std::string& arguments, const std::string& input = "",
               const std::string& shell_prefix = "") {
  const std::string err_path =
      (std::filesystem::temp_directory_path() / ("crisp_record_err_" + std::to_string(getpid())))
          .string();
  const std::string line = shell_prefix + (input.empty() ? "" : "printf '" + input + "' | ") +
                           std::string(CRISP_BINARY) + " " + arguments + " 2>" + err_path;
  const test::CommandResult run = test::runShell(line);
  std::ifstream err_file(err_path);
  std::stringstream err;
  err << err_file.rdbuf();
  std::filesystem::remove(err_path);
  return {run.exit_code, run.out, err.str()};
}

json recording(const CrispRun& run) {
  try {
    return json::parse(run.out).at("recording");
  } catch (const std::exception&) {
    ADD_FAILURE() << "no recording in the JSON summary: " << run.out << run.err;
    return json::object();
  }
}

TEST(RecordCli, FixedLengthEpisodesAreAllThereInTheRobomimicLayout) {
  const auto dir = test::freshDirectory("cli_fixed");
  const CrispRun run =
      crisp("record --robot fr3 --demo figure-eight --fast --duration 10 --json --out " +
            dir.string() + " --episode-length 1 --episodes 3");
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const json r = recording(run);
  EXPECT_EQ(r["episodes_saved"], 3);
  EXPECT_EQ(r["samples_written"], 90);
  EXPECT_EQ(r["samples_expected"], 90);
  EXPECT_EQ(r["samples_lost"], 0);
  EXPECT_TRUE(r["quit"].get<bool>());  // --episodes ended the run before --duration
  // At most 64 samples (2.1 s) ahead of the recorder, the free-running loop stops near 3 s.
  EXPECT_LT(json::parse(run.out)["duration_s"].get<double>(), 3.0 + 64.0 / 30.0 + 0.3);
  const std::string path = r["path"];
  EXPECT_EQ(std::filesystem::path(path).parent_path(), dir);
  const test::CommandResult check = test::checkEpisodes(path, "demo_0:30,demo_1:30,demo_2:30", 30);
  EXPECT_EQ(check.exit_code, 0) << check.out;
}

TEST(RecordCli, CommandFileStartsSavesAndDiscards) {
  const auto dir = test::freshDirectory("cli_commands");
  const std::string commands = (dir / "commands.txt").string();
  std::ofstream(commands) << "# two kept, one thrown away\nstart\nwait 1\nsave\nstart\nwait 0.5\n"
                             "discard\nstart\nwait 0.5\nsave\nquit\n";
  const CrispRun run = crisp("record --robot fr3 --fast --duration 10 --json --out " +
                             dir.string() + " --commands " + commands);
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const json r = recording(run);
  EXPECT_EQ(r["episodes_saved"], 2);
  EXPECT_EQ(r["episodes_discarded"], 1);
  ASSERT_EQ(r["demos"].size(), 2u);
  EXPECT_EQ(r["demos"][1]["name"], "demo_1");  // numbered in the order saved, no hole
  const test::CommandResult check = test::checkEpisodes(r["path"], "demo_0:30,demo_1:15", 30);
  EXPECT_EQ(check.exit_code, 0) << check.out;
}

TEST(RecordCli, RunRecordsAtTheChosenFpsWithCommandsOnStdin) {
  const auto dir = test::freshDirectory("cli_run");
  const CrispRun run = crisp(
      "run --robot fr3 --preset joint_impedance --fast --duration 10 --json "
      "--record-episodes " +
          dir.string() + " --fps 10 --commands -",
      "start\\nwait 2\\nsave\\nquit\\n");
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const json r = recording(run);
  EXPECT_EQ(r["episodes_saved"], 1);
  const test::CommandResult check =
      test::checkEpisodes(r["path"], "demo_0:20", 10, 7, "fr3", "joint_impedance");
  EXPECT_EQ(check.exit_code, 0) << check.out;
}

TEST(RecordCli, TeleopRecordsTheFollower) {
  const auto dir = test::freshDirectory("cli_teleop");
  const CrispRun run = crisp("record --teleop fr3:sim fr3:sim --fast --duration 5 --json --out " +
                             dir.string() + " --episode-length 1 --episodes 1");
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const json r = recording(run);
  EXPECT_EQ(r["episodes_saved"], 1);
  EXPECT_EQ(r["samples_lost"], 0);
  const test::CommandResult check = test::checkEpisodes(r["path"], "demo_0:30", 30);
  EXPECT_EQ(check.exit_code, 0) << check.out;
}

TEST(RecordCli, KeysOnATerminalStartSaveAndQuit) {
  // script(1) gives the run a terminal; the keys reach it through /dev/tty in raw mode.
  if (!std::filesystem::exists("/usr/bin/script")) GTEST_SKIP() << "no script(1)";
  const auto dir = test::freshDirectory("cli_keys");
  const test::CommandResult run = test::runShell(
      "(sleep 2; printf r; sleep 1; printf s; sleep 0.5; printf q) | /usr/bin/script -qfec '" +
      std::string(CRISP_BINARY) + " run --robot fr3 --duration 30 --no-status --record-episodes " +
      dir.string() + "' /dev/null 2>&1");
  EXPECT_EQ(run.exit_code, 0) << run.out;
  EXPECT_NE(run.out.find("r start, s save, d discard, q quit"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("stopped by recording quit"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("1 episodes saved"), std::string::npos) << run.out;
}

TEST(RecordCli, UnwritableFolderIsAClearFailureBeforeTheRun) {
  const auto dir = test::freshDirectory("cli_unwritable");
  const std::string file = (dir / "a_file").string();
  std::ofstream(file) << "not a folder\n";
  const CrispRun run = crisp("record --robot fr3 --fast --duration 1 --episode-length 0.5 --out " +
                             file + "/episodes");
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  EXPECT_NE(run.err.find(file + "/episodes"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("cannot create the folder"), std::string::npos) << run.err;
  EXPECT_EQ(run.out.find("ticks"), std::string::npos) << "the run went on: " << run.out;
}

TEST(RecordCli, AFailedWriteLosesTheEpisodeLoudlyAndTheRunGoesOn) {
#if CRISP_THREAD_SANITIZER
  GTEST_SKIP() << "ulimit -f makes ThreadSanitizer's runtime fault (SIGBUS in its shadow "
                  "memory) before crisp starts; the other builds run this test";
#endif
  // A file size limit (ulimit -f, in KiB; SIGXFSZ ignored so that write fails with EFBIG)
  // lets the file start and one demo in, then refuses what follows.
  const auto dir = test::freshDirectory("cli_write_error");
  const CrispRun run = crisp("record --robot fr3 --fast --duration 10 --json --out " +
                                 dir.string() + " --episode-length 1 --episodes 3",
                             "", "trap '' XFSZ; ulimit -f 40; ");
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;
  const json summary = json::parse(run.out, nullptr, false);
  ASSERT_TRUE(summary.is_object()) << run.out << run.err;
  EXPECT_TRUE(summary["faults"].empty());  // the arm was controlled throughout
  const json& r = summary["recording"];
  ASSERT_GE(r["episodes_lost"].size(), 1u) << r;
  const std::string path = r["path"];
  EXPECT_NE(r["episodes_lost"][0]["error"].get<std::string>().find(path), std::string::npos) << r;
  EXPECT_NE(run.err.find("is lost"), std::string::npos) << run.err;
}

TEST(RecordCli, BadOptionsAreUsageErrorsNamingTheOption) {
  const auto dir = test::freshDirectory("cli_usage");
  const std::string commands = (dir / "commands.txt").string();
  std::ofstream(commands) << "start\nsvae\n";
  CrispRun run = crisp("record --robot fr3 --fast --duration 1 --out " + dir.string() +
                       " --commands " + commands);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find(commands + " line 2"), std::string::npos) << run.err;
  run = crisp("run --robot fr3 --fast --duration 1 --targets - --record-episodes " + dir.string() +
              " --commands -");
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--commands -"), std::string::npos) << run.err;
  run = crisp("run --robot fr3 --fast --duration 1 --record-episodes " + dir.string());
  EXPECT_EQ(run.exit_code, 2);  // no terminal here: nothing would start an episode
  EXPECT_NE(run.err.find("--episode-length"), std::string::npos) << run.err;
  run = crisp("record --robot fr3 --fast --duration 1 --episode-length 1 --fps 5000 --out " +
              dir.string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--fps"), std::string::npos) << run.err;
}

// A real-time record run (the loop at its deadlines, the recorder rendering nothing): every demo's
// 1 kHz control stream is there, no row lost, and it is the log CSV of the same run, row for row.
TEST(RecordCli, TheControlStreamOfEachDemoIsTheLogsRowsOfItsTicks) {
  const auto dir = test::freshDirectory("cli_control");
  const std::string log = (dir / "run.csv").string();
  const CrispRun run = crisp("record --robot fr3 --demo figure-eight --duration 2 --json --out " +
                             dir.string() + " --episode-length 0.5 --episodes 3 --log " + log);
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  const json r = recording(run);
  EXPECT_EQ(r["episodes_saved"], 3);
  EXPECT_EQ(r["control_rows_lost"], 0);
  // 15 samples a demo, at ticks 500 d + 0, 33 (rounded), ..., 467: 468 rows each.
  EXPECT_EQ(r["control_rows_written"], 3 * 468);
  const test::CommandResult check =
      test::checkEpisodes(r["path"], "demo_0:15,demo_1:15,demo_2:15", 30);
  EXPECT_EQ(check.exit_code, 0) << check.out;
  const test::CommandResult against = test::runShell(
      "/usr/bin/python3 " + std::string(CRISP_TEST_SUPPORT_DIR) + "/check_control_against_log.py " +
      r["path"].get<std::string>() + " " + log + " 2>&1");
  EXPECT_EQ(against.exit_code, 0) << against.out;
  EXPECT_NE(against.out.find("ok"), std::string::npos) << against.out;
}

}  // namespace
}  // namespace crisp
