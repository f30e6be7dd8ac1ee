// The newline-delimited JSON targets of `crisp run --targets -` (TargetStream::handleLine),
// for the FR3 with its gripper (so gripper lines are checked against the Franka Hand's
// figures), with the parameter setter of crisp run (presets::setParameter on a copy of
// the preset): every line is handled as the reader thread does (CR stripped, blank lines
// skipped) until the first error, which must name the source and the line.
#include <cstdint>
#include <memory>
#include <string>

#include "crisp/control/controller.hpp"
#include "crisp/loop/backend.hpp"
#include "crisp/loop/control_law.hpp"
#include "crisp/loop/control_loop.hpp"
#include "crisp/loop/target_stream.hpp"
#include "crisp/presets/presets.hpp"
#include "fr3_gripper.hpp"
#include "fuzz_support.hpp"
#include "idle_loop.hpp"

namespace {

// The loop is never started: handleLine only publishes into its mailboxes.
struct Stream {
  Stream()
      : base(crisp::presets::loadRobotPreset(std::string(CRISP_DATA_DIR) + "/robots/fr3",
                                             "cartesian_impedance", crisp::fuzz::fr3Model())),
        live(base),
        idle(crisp::fuzz::fr3Model(), crisp::fuzz::fr3Gripper()),
        parameters(idle.loop.claimParameters("fuzz parameters")),
        stream(-1, "stdin", idle.loop,
               [this](const crisp::loop::TargetStream::ParameterChanges& changes) {
                 try {
                   for (const auto& [key, value] : changes)
                     crisp::presets::setParameter(live, key, value, crisp::fuzz::fr3Model());
                 } catch (const std::exception& e) {  // what crisp run does
                   return std::string(e.what());
                 }
                 try {  // setParameter validated the whole set
                   crisp::control::validateParameters(live.parameters, crisp::fuzz::fr3Model());
                 } catch (const crisp::control::ParameterError&) {
                   CRISP_FUZZ_CHECK(false);
                 }
                 parameters.publish(live.parameters);
                 return std::string();
               }) {}

  crisp::presets::LoadedPreset base, live;
  crisp::fuzz::IdleLoop idle;
  crisp::loop::ParameterPublisher parameters;
  crisp::loop::TargetStream stream;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Stream* fixture = new Stream();  // never destroyed: no thread to join at exit
  fixture->live = fixture->base;
  const std::string text(reinterpret_cast<const char*>(data), size);
  int line_number = 0;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    start = end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    const std::string problem = fixture->stream.handleLine(line, line_number);
    if (!problem.empty()) {
      CRISP_FUZZ_CHECK(problem.rfind("stdin:" + std::to_string(line_number) + ": ", 0) == 0);
      break;
    }
  }
  return 0;
}
