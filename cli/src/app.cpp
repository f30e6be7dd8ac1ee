// The crisp command line: every subcommand registered on one CLI11 app, parsed and run.
#include "app.hpp"

#include <CLI/CLI.hpp>
#include <iostream>

#include "command.hpp"
#include "crisp/loop/writer_claim.hpp"
#include "crisp/session/robot_catalog.hpp"

namespace crisp::cli {

int runCrisp(int argc, char** argv, const char* version, const char* git_commit) {
  CLI::App app{"crisp: compliant torque control for robot arms (see man crisp)", "crisp"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("crisp ") + version + " (" + git_commit + ")");
  std::string data_dir;
  app.add_option("--data-dir", data_dir,
                 "Folder with robots/ (default: $CRISP_DATA_DIR, then the installed "
                 "PREFIX/share/crisp, then the source tree of a build)");
  int exit_code = 0;
  addRobotsCommand(app, exit_code);
  addInfoCommand(app, exit_code);
  addDynamicsCommand(app, exit_code);
  addLawCommand(app, exit_code);
  addValidateDynamicsCommand(app, exit_code);
  addBenchCommand(app, exit_code);
  addRunCommand(app, exit_code);
  addIdentifyFrictionCommand(app, exit_code);
  addExciteCommand(app, exit_code);
  addCanCommand(app, exit_code);
  addTeleopCommand(app, exit_code);
  addTopicsCommand(app, exit_code);
  addRecordCommand(app, exit_code);
  addViewCommand(app, exit_code);
  addCompleteCommand(app, exit_code);
  app.parse_complete_callback([&] {
    if (!data_dir.empty()) session::setDataDirectoryOverride(data_dir);
  });

  const std::string command = argc > 1 ? argv[1] : "";
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "crisp: " << e.what() << "\nRun 'crisp --help' or 'crisp COMMAND --help'.\n";
    return kExitUsage;
  } catch (const UsageError& e) {
    std::cerr << "crisp " << command << ": " << e.what() << "\n";
    return kExitUsage;
  } catch (const loop::ClaimError& e) {  // two sources for one mailbox: bad usage
    std::cerr << "crisp " << command << ": " << e.what() << "\n";
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "crisp " << command << ": error: " << e.what() << "\n";
    return kExitFailure;
  }
  return exit_code;
}

}  // namespace crisp::cli
