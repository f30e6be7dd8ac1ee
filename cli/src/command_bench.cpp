// crisp bench: the benchmark commands, one file each.
#include "command.hpp"

namespace crisp::cli {

void addBenchCommand(CLI::App& app, int& exit_code) {
  auto* bench = app.add_subcommand("bench", "Benchmarks");
  bench->require_subcommand(1);
  addBenchDynamicsCommand(*bench, exit_code);
  addBenchControllersCommand(*bench, exit_code);
  addBenchDdsCommand(*bench, exit_code);
  addBenchFaultsCommand(*bench, exit_code);
  addBenchGraspCommand(*bench, exit_code);
  addBenchCamerasCommand(*bench, exit_code);
}

}  // namespace crisp::cli
