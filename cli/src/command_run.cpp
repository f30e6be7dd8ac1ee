// crisp run: placeholder until the loop issue fills it in.
#include "command.hpp"

namespace crisp::cli {

void addRunCommand(CLI::App& app, int& exit_code) {
  auto* command = app.add_subcommand("run", "Run the controller (not built yet)");
  command->allow_extras();
  command->callback([&exit_code] {
    throw std::runtime_error("crisp run is not implemented yet");
    exit_code = 1;
  });
}

}  // namespace crisp::cli
