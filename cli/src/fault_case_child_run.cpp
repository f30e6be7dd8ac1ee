// A campaign case through a child `crisp run` (the same binary): the emulated CAN bus with
// its --can-emulate-* faults, a log that cannot be written, SIGTERM. What the robot did
// comes from the child's JSON summary and its log file.
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <thread>

#include "child_process.hpp"
#include "fault_campaign.hpp"
#include "log_audit.hpp"

namespace crisp::cli {
namespace {

using nlohmann::json;

constexpr double kChildTimeoutS = 120.0;  // a case that hangs fails instead of blocking

// Waits for the child's exit, killing it after the timeout.
int waitWithTimeout(ChildProcess& child) {
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(kChildTimeoutS);
  while (child.running()) {
    if (std::chrono::steady_clock::now() > deadline) {
      child.signal(SIGKILL);
      child.wait();
      throw std::runtime_error("crisp run did not finish within the time limit");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return child.wait();
}

void addCanCounters(const json& can, FaultObservation& o) {
  double missing = 0, late = 0, malformed = 0;
  for (const json& m : can["motors"]) {
    missing += m["missing"].get<double>();
    late += m["late"].get<double>();
    malformed += m["malformed"].get<double>();
  }
  o.counters["can_missing"] = missing;
  o.counters["can_late"] = late;
  o.counters["can_malformed"] = malformed;
  o.counters["can_unknown_frames"] = can["unknown_frames"].get<double>();
}

}  // namespace

FaultObservation runChildCase(const FaultCase& fault_case, const CampaignContext& context) {
  const std::string log_path =
      fault_case.log_path_override.empty()
          ? (std::filesystem::path(context.work_directory) / (fault_case.name + ".csv")).string()
          : fault_case.log_path_override;
  std::vector<std::string> argv = {context.crisp_binary, "run"};
  for (const std::string& a : fault_case.run_arguments) argv.push_back(a);
  for (const char* a : {"--json", "--no-status", "--log"}) argv.emplace_back(a);
  argv.push_back(log_path);

  ChildProcess child(argv);
  if (fault_case.kind == FaultCaseKind::kSigterm) {
    std::this_thread::sleep_for(std::chrono::duration<double>(fault_case.signal_after_s));
    child.signal(SIGTERM);
  }
  FaultObservation o;
  o.exit_code = waitWithTimeout(child);
  json summary;
  try {
    summary = json::parse(child.out());
  } catch (const json::exception&) {
    throw std::runtime_error("crisp run (exit " + std::to_string(o.exit_code) +
                             ") printed no JSON summary");
  }
  o.ticks = summary["ticks"].get<std::uint64_t>();
  o.ring_drops = summary["ring_drops"].get<std::uint64_t>();
  // A device such as /dev/full is not read back (it reads as endless zeros).
  const LogAudit audit = fault_case.log_path_override.empty() ? auditLog(log_path) : LogAudit{};
  o.log_rows = audit.readable ? audit.rows : 0;
  o.log_ticks_contiguous = audit.readable && audit.ticks_contiguous;
  if (summary.contains("log") && summary["log"].is_object() &&
      summary["log"]["rows"].get<std::uint64_t>() != o.log_rows && audit.readable)
    o.error = "the summary's log rows differ from the rows in the file";
  const json& faults = summary["faults"];
  if (!faults.empty()) {
    const json& f = faults[0];
    o.response = FaultResponse::kSafeState;
    o.reason = f["reason"].get<std::string>();
    o.text = f["detail"].get<std::string>();
    o.ticks_to_response =
        f["tick"].get<std::int64_t>() - static_cast<std::int64_t>(fault_case.inject_tick);
  } else if (summary["stopped_by"] == "signal") {
    o.response = FaultResponse::kStop;
    o.text = "stopped by signal";
  }
  if (summary.contains("backend_error"))
    o.text += "; " + summary["backend_error"].get<std::string>();
  if (summary["log"].is_object() && summary["log"].contains("error"))
    o.text += "; " + summary["log"]["error"].get<std::string>();
  if (summary.contains("can")) addCanCounters(summary["can"], o);
  o.counters["max_torque_step_nm"] = summary["max_torque_step_nm"].get<double>();
  o.counters["overruns"] = summary["loop"]["overruns"].get<double>();
  if (fault_case.kind == FaultCaseKind::kSigterm && audit.readable) {
    o.counters["stopping_ticks"] = static_cast<double>(audit.stopping_rows);
    o.counters["speed_at_signal_rad_s"] = audit.stopping_start_speed;
    o.counters["speed_at_stop_rad_s"] = audit.last_row_speed;
  }
  if (fault_case.log_path_override.empty()) std::filesystem::remove(log_path);
  return o;
}

}  // namespace crisp::cli
