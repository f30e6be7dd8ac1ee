#pragma once
// What every subcommand shares: how it reports bad usage and its exit status.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "crisp/loop/realtime.hpp"
#include "crisp/session/episode_recording.hpp"
#include "usage_error.hpp"

namespace crisp::cli {

// Each subcommand registers itself on the app; its callback stores the exit code.
void addRobotsCommand(CLI::App& app, int& exit_code);
void addInfoCommand(CLI::App& app, int& exit_code);
void addDynamicsCommand(CLI::App& app, int& exit_code);
void addLawCommand(CLI::App& app, int& exit_code);
void addValidateDynamicsCommand(CLI::App& app, int& exit_code);
void addBenchCommand(CLI::App& app, int& exit_code);
void addBenchDynamicsCommand(CLI::App& bench, int& exit_code);
void addBenchControllersCommand(CLI::App& bench, int& exit_code);
// crisp record registers run and teleop with its own recording choices: they are then not
// options of theirs.
void addRunCommand(CLI::App& app, int& exit_code,
                   const session::RecordingOptions* recording = nullptr);
void addIdentifyFrictionCommand(CLI::App&, int&);
void addExciteCommand(CLI::App&, int&);
void addCanCommand(CLI::App& app, int& exit_code);
void addTeleopCommand(CLI::App& app, int& exit_code,
                      const session::RecordingOptions* recording = nullptr);
void addTopicsCommand(CLI::App& app, int& exit_code);
void addRecordCommand(CLI::App& app, int& exit_code);
void addBenchDdsCommand(CLI::App& bench, int& exit_code);
void addBenchFaultsCommand(CLI::App& bench, int& exit_code);
void addBenchGraspCommand(CLI::App& bench, int& exit_code);
void addBenchCamerasCommand(CLI::App& bench, int& exit_code);
void addCompleteCommand(CLI::App& app, int& exit_code);
void addViewCommand(CLI::App& app, int& exit_code);

// Parses "v1,v2,...,vn" (n given) for options such as --q.
std::vector<double> parseVector(const std::string& text, std::size_t expected, const char* option);

void printJson(const nlohmann::json& value);

// --realtime's value as run and teleop take it: empty (not given) off, try, or require.
loop::RealtimeMode parseRealtimeMode(const std::string& text);

}  // namespace crisp::cli
