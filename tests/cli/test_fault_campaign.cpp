// `crisp bench faults` as CI runs it: the whole campaign exits 0 and every case shows the
// outcome written here (response and reason), so loosening an expectation in the campaign
// does not pass unnoticed; a case given a wrong expectation makes the command exit 1.
#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "shell_command.hpp"

namespace crisp {
namespace {

const std::string kBench = std::string(CRISP_BINARY) + " bench faults --robot fr3 ";

struct Outcome {
  std::string response;
  std::string reason;  // empty: no fault
  bool log_complete = true;
};

// What the robot must do about each fault (crisp-run(1), FAULTS).
const std::map<std::string, Outcome> kExpected = {
    {"target_silence", {"hold", ""}},
    {"nan_target", {"safe state", "external"}},
    {"inf_target", {"safe state", "external"}},
    {"nan_measured_position", {"safe state", "non_finite_state"}},
    {"inf_measured_velocity", {"safe state", "non_finite_state"}},
    {"nan_measured_torque", {"safe state", "non_finite_state"}},
    {"target_outside_workspace", {"keeps running", ""}},
    {"joint_past_limit", {"safe state", "joint_velocity"}},
    {"torque_saturation", {"keeps running", ""}},
    {"limit_lift_attempt", {"keeps running", ""}},
    {"wrench_target_too_large", {"safe state", "external"}},
    {"can_reply_loss_1pct", {"keeps running", ""}},
    {"can_reply_loss_10pct", {"safe state", "backend_timeout"}},
    {"can_reply_loss_100pct", {"safe state", "backend_timeout"}},
    {"can_reply_delayed", {"safe state", "backend_timeout"}},
    {"can_reply_slightly_late", {"safe state", "backend_timeout"}},
    {"can_motor_error", {"safe state", "backend_error"}},
    {"can_corrupted_frames", {"safe state", "backend_error"}},
    {"log_disk_full", {"safe state", "log_write_failed", false}},
    {"sigterm_mid_motion", {"stop", ""}},
    {"loop_stall", {"safe state", "loop_stall"}},
#ifdef CRISP_TEST_WITH_DDS
    {"second_instance", {"refused", ""}},
#endif
};

TEST(FaultCampaign, EveryCaseAsExpected) {
  const test::CommandResult run = test::runShell(kBench + "--json 2>/dev/null");
  EXPECT_EQ(run.exit_code, 0) << run.out;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  // First, one short line per case that went otherwise (a CI log may show little more).
  std::string otherwise;
  for (const nlohmann::json& c : j["cases"]) {
    if (c["passed"].get<bool>()) continue;
    const nlohmann::json& o = c["observed"];
    otherwise += c["name"].get<std::string>() + ": " + o["description"].dump() + ", error " +
                 o["error"].dump() + ", mismatches " + c["mismatches"].dump() + "; ";
  }
  EXPECT_EQ(otherwise, "");
  EXPECT_TRUE(j["all_as_expected"].get<bool>());
  ASSERT_EQ(j["cases"].size(), kExpected.size());
  for (const nlohmann::json& c : j["cases"]) {
    const std::string name = c["name"];
    SCOPED_TRACE(name + ": " + c.dump(2));
    ASSERT_EQ(kExpected.count(name), 1u);
    const Outcome& expected = kExpected.at(name);
    EXPECT_TRUE(c["passed"].get<bool>());
    EXPECT_TRUE(c["mismatches"].empty());
    const nlohmann::json& o = c["observed"];
    EXPECT_EQ(o["response"], expected.response);
    EXPECT_EQ(o["reason"].is_null() ? "" : o["reason"].get<std::string>(), expected.reason);
    EXPECT_EQ(o["log_complete"].get<bool>(), expected.log_complete);
    EXPECT_EQ(c["expected"]["response"], expected.response);
    if (expected.response == "safe state" || expected.response == "hold") {
      EXPECT_TRUE(o["detected"].get<bool>());
      EXPECT_LE(o["ticks_to_response"].get<int>(), c["expected"]["max_ticks"].get<int>());
    }
    if (expected.log_complete) {
      EXPECT_EQ(o["log_rows"], o["ticks"]);
    }
  }
}

TEST(FaultCampaign, WrongExpectationFailsTheCommand) {
  const test::CommandResult run = test::runShell(
      kBench +
      "--case nan_measured_position --testing-wrong-expectation nan_measured_position --json "
      "2>/dev/null");
  EXPECT_EQ(run.exit_code, 1) << run.out;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  ASSERT_EQ(j["cases"].size(), 1u);
  EXPECT_FALSE(j["cases"][0]["passed"].get<bool>());
  EXPECT_FALSE(j["cases"][0]["mismatches"].empty());
  EXPECT_FALSE(j["all_as_expected"].get<bool>());
  EXPECT_EQ(j["failed"], 1);
}

TEST(FaultCampaign, UnknownCaseIsBadUsage) {
  const test::CommandResult run = test::runShell(kBench + "--case no_such_case 2>&1");
  EXPECT_EQ(run.exit_code, 2) << run.out;
  EXPECT_NE(run.out.find("no case 'no_such_case'"), std::string::npos) << run.out;
}

}  // namespace
}  // namespace crisp
