// crisp bench controllers: placeholder until the control issue fills it in.
#include "command.hpp"

namespace crisp::cli {

void addBenchControllersCommand(CLI::App& bench, int& exit_code) {
  auto* command = bench.add_subcommand("controllers", "Controller benchmarks (not built yet)");
  command->callback([&exit_code] {
    throw std::runtime_error("crisp bench controllers is not implemented yet");
    exit_code = 1;
  });
}

}  // namespace crisp::cli
