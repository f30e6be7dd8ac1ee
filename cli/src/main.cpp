// crisp: compliant torque control for robot arms driven by policies and teleoperation.
#include "app.hpp"
#include "version.hpp"

int main(int argc, char** argv) {
  return crisp::cli::runCrisp(argc, argv, crisp::cli::kVersion, crisp::cli::kGitCommit);
}
