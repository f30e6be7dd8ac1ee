// crisp bench dds: the network bridge measured on loopback. It starts `crisp run --dds` as a
// second process and, as a client on its own participant, streams pose targets and reads
// joint_states: target-to-loop latency (from the target's stamp to the wake-up of the first
// tick that used it, timed by the run's bridge) and joint_states loss on reliable QoS.
#include <fmt/core.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <random>
#include <thread>

#include "child_process.hpp"
#include "command.hpp"
#include "crisp/dds/robot_client.hpp"

namespace crisp::cli {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

struct BenchDdsOptions {
  std::string robot = "fr3";
  double duration = 10.0;
  double target_rate = 100.0;
  double joint_rate = 1000.0;
  double loop_rate = 1000.0;
  int domain = -1;  // -1: one of its own, so that nothing else on the machine interferes
  bool json = false;
};

int benchDds(const BenchDdsOptions& o) {
  if (!(o.duration > 0.0 && o.duration <= 3600.0))
    throw UsageError("--duration must be within (0, 3600] s");
  if (!(o.target_rate > 0.0 && o.target_rate <= 1000.0))
    throw UsageError("--target-rate must be within (0, 1000] Hz");
  if (!(o.loop_rate >= 100.0 && o.loop_rate <= 10000.0))
    throw UsageError("--loop-rate must be within 100..10000 Hz");
  if (!(o.joint_rate > 0.0 && o.joint_rate <= 10000.0))
    throw UsageError("--joint-rate must be within (0, 10000] Hz");
  dds::DdsConfig config;
  config.domain = o.domain >= 0 ? o.domain : 100 + static_cast<int>(getpid() % 100);
  config.ns = fmt::format("crisp_bench_{}", getpid());
  try {
    dds::validateConfig(config);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }

  ChildProcess run({selfExecutable(), "run", "--robot", o.robot, "--dds", "--namespace", config.ns,
                    "--domain", std::to_string(config.domain), "--rate",
                    fmt::format("{}", o.loop_rate), "--dds-joint-rate",
                    fmt::format("{}", o.joint_rate), "--json", "--no-status"});
  dds::ClientOptions client_options;
  client_options.keep_all_states = true;  // count every joint_states message
  dds::RobotClient client(config, client_options);
  if (!client.waitForRobot(60.0)) {
    run.signal(SIGINT);
    run.wait();
    throw std::runtime_error("crisp run --dds did not appear on loopback within 60 s");
  }
  const dds::ClientCounts before = client.counts();
  const dds::PoseValue start = *client.currentPose();

  // A 2 cm circle at 0.5 Hz around the start pose: every target differs from the last.
  const auto begin = Clock::now();
  const auto period = std::chrono::duration<double>(1.0 / o.target_rate);
  std::uint64_t sent = 0;
  // Each target at a random phase within a loop period: a rate that divides the loop's would
  // otherwise meet the ticks at one fixed phase and measure only that.
  std::mt19937 random(7);
  std::uniform_int_distribution<int> phase_us(0, static_cast<int>(1e6 / o.loop_rate) - 1);
  for (auto next = begin; Clock::now() - begin < std::chrono::duration<double>(o.duration);) {
    const double t = std::chrono::duration<double>(Clock::now() - begin).count();
    dds::PoseValue target = start;
    target.stamp = {};
    target.position[0] += 0.02 * std::sin(2.0 * M_PI * 0.5 * t);
    target.position[1] += 0.02 * (std::cos(2.0 * M_PI * 0.5 * t) - 1.0);
    if (client.setTargetPose(target)) ++sent;
    next += std::chrono::duration_cast<Clock::duration>(period);
    const auto send_at = next + std::chrono::microseconds(phase_us(random));
    while (Clock::now() < send_at) {
      client.counts();  // keeps the KEEP_ALL history short
      std::this_thread::sleep_for(
          std::min<Clock::duration>(std::chrono::microseconds(500), send_at - Clock::now()));
    }
  }
  run.signal(SIGINT);
  // Everything the robot wrote reaches this reader before its writer goes away.
  const auto gone_by = Clock::now() + std::chrono::seconds(30);
  while (client.jointStatesWriters() > 0 && Clock::now() < gone_by)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const int run_exit = run.wait();
  const dds::ClientCounts after = client.counts();
  json summary;
  try {
    summary = json::parse(run.out());
  } catch (const json::exception&) {
    throw std::runtime_error(
        fmt::format("crisp run --dds ended with {} and no JSON summary", run_exit));
  }
  const json& bridge = summary.at("dds");
  const json& states = bridge.at("states").at(dds::topicName(config.ns, "joint_states"));
  const std::uint64_t published = states.at("published_while_matched").get<std::uint64_t>();
  const std::uint64_t received = after.joint_states;
  const json& pose_target = bridge.at("targets").at(dds::topicName(config.ns, "target_pose"));
  json result = {
      {"robot", o.robot},
      {"domain", config.domain},
      {"duration_s", o.duration},
      {"loop_rate_hz", o.loop_rate},
      {"targets_sent", sent},
      {"targets_accepted", pose_target.at("accepted")},
      {"target_latency_us", bridge.at("latency_us")},
      {"joint_states",
       {{"rate_hz", o.joint_rate},
        {"published_while_matched", published},
        {"received", received},
        {"received_before_targets", before.joint_states},
        {"lost", published > received ? published - received : 0},
        {"ticks_skipped_by_bridge", states.at("ticks_skipped")}}},
      {"run_exit_code", run_exit},
      {"loop_overruns", summary.at("loop").at("overruns")},
  };
  if (o.json) {
    printJson(result);
  } else {
    const json& transport = result["target_latency_us"]["transport"];
    const json& to_tick = result["target_latency_us"]["to_tick"];
    fmt::print("crisp bench dds: {} over loopback, {} s, targets at {} Hz\n", o.robot, o.duration,
               o.target_rate);
    fmt::print("  targets       {} sent, {} accepted by the loop\n", sent,
               pose_target.at("accepted").get<std::uint64_t>());
    fmt::print("  transport     stamp to bridge: p50 {:.1f} us, p99 {:.1f} us, max {:.1f} us\n",
               transport["p50"].get<double>(), transport["p99"].get<double>(),
               transport["max"].get<double>());
    fmt::print(
        "  to loop tick  stamp to tick wake-up: p50 {:.1f} us, p99 {:.1f} us, max {:.1f} us"
        " ({} measured)\n",
        to_tick["p50"].get<double>(), to_tick["p99"].get<double>(), to_tick["max"].get<double>(),
        to_tick["count"].get<std::uint64_t>());
    fmt::print(
        "  joint_states  {} Hz: {} published while matched, {} received, {} lost; "
        "{} ticks skipped by the bridge\n",
        o.joint_rate, published, received, result["joint_states"]["lost"].get<std::uint64_t>(),
        states.at("ticks_skipped").get<std::uint64_t>());
  }
  return run_exit == 0 ? 0 : kExitFailure;
}

}  // namespace

void addBenchDdsCommand(CLI::App& bench, int& exit_code) {
  auto* command = bench.add_subcommand(
      "dds", "Target-to-loop latency and joint_states loss of crisp run --dds on loopback");
  auto options = std::make_shared<BenchDdsOptions>();
  command->add_option("--robot", options->robot, "Robot of the crisp run (default fr3)");
  command->add_option("--duration", options->duration,
                      "Seconds of targets after discovery (default 10)");
  command->add_option("--target-rate", options->target_rate,
                      "Pose targets per second (Hz, default 100)");
  command->add_option("--joint-rate", options->joint_rate,
                      "joint_states rate of the run (Hz, default 1000)");
  command->add_option("--loop-rate", options->loop_rate,
                      "Loop rate of the run (Hz, default 1000): targets wait for its ticks");
  command->add_option("--domain", options->domain,
                      "DDS domain id (default: 100 + pid % 100, one of its own)");
  command->add_flag("--json", options->json, "Print the results as one JSON object");
  command->callback([options, &exit_code] { exit_code = benchDds(*options); });
}

}  // namespace crisp::cli
