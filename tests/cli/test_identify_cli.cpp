// `crisp identify-friction` as users run it: on a CSV of a simulated FR3, its JSON, preset
// fragment and plot; and every kind of bad input, with its message and exit code.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include "shell_command.hpp"

#include <array>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "crisp/identify/friction_preset.hpp"
#include "crisp/presets/presets.hpp"
#include "synthetic_log.hpp"

namespace crisp {
namespace {

struct CommandResult {
  int exit_code;
  std::string out;  // stdout
  std::string err;  // stderr
};

CommandResult crisp(const std::string& arguments, const test::TempDir& dir) {
  const std::string err_file = dir.file("stderr.txt");
  const test::CommandResult run =
      test::runShell(std::string(CRISP_BINARY) + " " + arguments + " 2>" + err_file);
  std::ifstream err_stream(err_file);
  std::stringstream err;
  err << err_stream.rdbuf();
  return {run.exit_code, run.out, err.str()};
}

class IdentifyFrictionCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir();
    test::SyntheticLogOptions options;
    options.duration = 40.0;
    options.seed = 21;
    simulated_ = new test::SyntheticLog(test::simulateLog(options));
    test::writeLogCsv(dir_->file("fr3.csv"), simulated_->log, 0.05);
  }
  static void TearDownTestSuite() {
    delete simulated_;
    delete dir_;
  }
  // A copy of the simulated CSV's first `rows` lines (header included), each passed
  // through edit (line number from 1).
  static std::string variant(
      const std::string& name, std::size_t rows,
      const std::function<std::string(std::size_t, const std::string&)>& edit) {
    std::ifstream in(dir_->file("fr3.csv"));
    const std::string path = dir_->file(name);
    std::ofstream out(path);
    std::string line;
    for (std::size_t number = 1; number <= rows && std::getline(in, line); ++number)
      out << edit(number, line) << "\n";
    return path;
  }
  // Runs identify-friction on a bad log: exit code 1 and the expected text on stderr.
  static void expectFailure(const std::string& path, const std::string& expected,
                            const std::string& extra = "--robot fr3") {
    const CommandResult run = crisp("identify-friction " + path + " " + extra, *dir_);
    EXPECT_EQ(run.exit_code, 1) << run.err;
    EXPECT_NE(run.err.find(expected), std::string::npos) << run.err;
    EXPECT_EQ(run.err.rfind("crisp identify-friction: error: ", 0), 0u) << run.err;
  }
  static test::TempDir* dir_;
  static test::SyntheticLog* simulated_;
};
test::TempDir* IdentifyFrictionCli::dir_ = nullptr;
test::SyntheticLog* IdentifyFrictionCli::simulated_ = nullptr;

TEST_F(IdentifyFrictionCli, FitsWritesAPresetThatLoadsBackAndPlots) {
  const std::string out = dir_->file("friction.yaml"), plot = dir_->file("friction.svg");
  const CommandResult run = crisp("identify-friction " + dir_->file("fr3.csv") +
                                      " --robot fr3 --json --out " + out + " --plot " + plot,
                                  *dir_);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json result = nlohmann::json::parse(run.out);
  for (const char* key : {"robot", "samples", "joints", "rows", "repeats_dropped", "train_samples",
                          "test_samples", "model", "window", "mode"})
    EXPECT_TRUE(result.contains(key)) << key;
  EXPECT_EQ(result["robot"], "fr3");
  EXPECT_EQ(result["mode"], "fit");
  EXPECT_GT(result["repeats_dropped"].get<int>(), 1000);  // writeLogCsv's stale rows
  EXPECT_EQ(result["rows"].get<std::size_t>(),
            simulated_->log.samples() + result["repeats_dropped"].get<std::size_t>());
  const std::vector<identify::JointFriction> truth = test::fr3Friction();
  ASSERT_EQ(result["joints"].size(), 7u);
  std::vector<identify::JointFriction> reported;
  for (const nlohmann::json& joint : result["joints"]) {
    for (const char* key : {"joint", "fp1", "fp2", "fp3", "rms_before_train", "rms_after_train",
                            "rms_before_test", "rms_after_test", "r2_test", "verdict"})
      EXPECT_TRUE(joint.contains(key)) << key;
    const int j = joint["joint"].get<int>() - 1;
    EXPECT_EQ(joint["verdict"], "fitted");
    EXPECT_NEAR(joint["fp1"].get<double>(), truth[j].fp1, 0.05 * truth[j].fp1) << j + 1;
    EXPECT_NEAR(joint["fp3"].get<double>(), truth[j].fp3, 0.01) << j + 1;
    // The keys of earlier releases stay, with the same values (users' scripts read them).
    EXPECT_EQ(joint["phi1"], joint["fp1"]);
    EXPECT_EQ(joint["phi2"], joint["fp2"]);
    EXPECT_EQ(joint["phi3"], joint["fp3"]);
    EXPECT_LT(joint["rms_after_test"].get<double>(), 0.06);
    reported.push_back({joint["fp1"], joint["fp2"], joint["fp3"], 0.0, 0.0});
  }
  // The fragment holds the very numbers of the JSON.
  const std::vector<identify::JointFriction> loaded = identify::readFrictionPreset(out, 7);
  for (int j = 0; j < 7; ++j) {
    EXPECT_EQ(loaded[j].fp1, reported[j].fp1);
    EXPECT_EQ(loaded[j].fp2, reported[j].fp2);
    EXPECT_EQ(loaded[j].fp3, reported[j].fp3);
  }
  // The presets loader (crisp run --config) takes it and sets friction.fp1..fp3.
  const Model model = test::loadRobot(test::kRobots[0]);
  const presets::LoadedPreset preset = presets::loadPresetFile(out, model);
  for (int j = 0; j < 7; ++j) {
    EXPECT_EQ(preset.parameters.friction.fp1[j], reported[j].fp1);
    EXPECT_EQ(preset.parameters.friction.fp2[j], reported[j].fp2);
    EXPECT_EQ(preset.parameters.friction.fp3[j], reported[j].fp3);
  }
  // Evaluating the fragment on the same log reproduces the fit's held-out residuals.
  const CommandResult evaluate =
      crisp("identify-friction " + dir_->file("fr3.csv") + " --robot fr3 --json --evaluate " + out,
            *dir_);
  ASSERT_EQ(evaluate.exit_code, 0) << evaluate.err;
  const nlohmann::json evaluated = nlohmann::json::parse(evaluate.out);
  EXPECT_EQ(evaluated["mode"], "evaluate");
  for (int j = 0; j < 7; ++j) {
    EXPECT_EQ(evaluated["joints"][j]["verdict"], "evaluated");
    EXPECT_NEAR(evaluated["joints"][j]["rms_after_test"].get<double>(),
                result["joints"][j]["rms_after_test"].get<double>(), 1e-12);
  }
  // The plot: an SVG with one panel per joint, each with its fitted curve.
  std::ifstream svg_file(plot);
  std::stringstream svg;
  svg << svg_file.rdbuf();
  EXPECT_EQ(svg.str().rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.str().find("<svg"), std::string::npos);
  std::size_t curves = 0;
  for (std::size_t at = svg.str().find("class=\"curve\""); at != std::string::npos;
       at = svg.str().find("class=\"curve\"", at + 1))
    ++curves;
  EXPECT_EQ(curves, 7u);
  EXPECT_TRUE(svg.str().ends_with("</svg>\n"));
}

TEST_F(IdentifyFrictionCli, SelectedJointsAndTheViscousModelReachThePreset) {
  const std::string out = dir_->file("viscous.yaml");
  const CommandResult run =
      crisp("identify-friction " + dir_->file("fr3.csv") +
                " --robot fr3 --joints 2,5 --model sigmoid+viscous --loss huber --out " + out,
            *dir_);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("wrote " + out), std::string::npos) << run.out;
  std::ifstream file(out);
  std::stringstream text;
  text << file.rdbuf();
  EXPECT_NE(text.str().find("viscous: ["), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("joints 1, 3, 4, 6, 7 not fitted"), std::string::npos) << text.str();
  // Unfitted joints keep the robot description's values; the presets loader reads the
  // viscous terms too.
  const auto loaded = identify::readFrictionPreset(out, 7);
  const presets::LoadedPreset preset =
      presets::loadPresetFile(out, test::loadRobot(test::kRobots[0]));
  EXPECT_EQ(preset.parameters.friction.viscous[1], loaded[1].viscous);
  EXPECT_EQ(preset.parameters.friction.offset[4], loaded[4].offset);
  const auto published = test::fr3Friction();
  EXPECT_EQ(loaded[0].fp1, published[0].fp1);
  EXPECT_EQ(loaded[6].fp3, published[6].fp3);
  EXPECT_NEAR(loaded[1].fp1, published[1].fp1, 0.05 * published[1].fp1);
}

TEST_F(IdentifyFrictionCli, ExciteThenIdentifyRecoversThePlantsFriction) {
  // crisp excite drives the MuJoCo plant (its true friction: the robot description's, the
  // FR3 values of reference/robots.md) with the joint impedance preset; the sim reports the
  // torque it applied over the last tick, so the torque column lags the state by one.
  const std::string log = dir_->file("excited.csv");
  const CommandResult excite =
      crisp("excite --robot fr3 --duration 30 --seed 3 --log " + log + " --json", *dir_);
  ASSERT_EQ(excite.exit_code, 0) << excite.err;
  const nlohmann::json summary = nlohmann::json::parse(excite.out);
  EXPECT_EQ(summary["rows"], 30000);
  EXPECT_TRUE(summary["faults"].empty());
  EXPECT_TRUE(summary["plant_friction"].get<bool>());
  {  // fr3 carries the Franka Hand: the log ends with the gripper's columns, which the
     // reader passes over (extra columns are ignored).
    std::ifstream in(log);
    std::string header;
    std::getline(in, header);
    const std::string tail =
        ",compute_us,gripper_opening,gripper_target,gripper_force,gripper_grasp";
    ASSERT_GE(header.size(), tail.size());
    EXPECT_EQ(header.substr(header.size() - tail.size()), tail) << header;
  }
  const CommandResult fit =
      crisp("identify-friction " + log + " --robot fr3 --torque-lag 1 --json", *dir_);
  ASSERT_EQ(fit.exit_code, 0) << fit.err;
  const nlohmann::json result = nlohmann::json::parse(fit.out);
  const std::vector<identify::JointFriction> truth = test::fr3Friction();
  for (const nlohmann::json& joint : result["joints"]) {
    const int j = joint["joint"].get<int>() - 1;
    ASSERT_EQ(joint["verdict"], "fitted") << j + 1;
    EXPECT_NEAR(joint["fp1"].get<double>(), truth[j].fp1, 0.05 * truth[j].fp1) << j + 1;
    EXPECT_NEAR(joint["fp3"].get<double>(), truth[j].fp3, 0.01) << j + 1;
    EXPECT_LT(joint["rms_after_test"].get<double>(), 0.01) << j + 1;  // no noise in the plant
  }
  EXPECT_EQ(crisp("excite --robot fr3 --duration 1", *dir_).exit_code, 2);  // no --log
}

TEST_F(IdentifyFrictionCli, MissingAndMisnamedColumnsAreNamed) {
  expectFailure(variant("misnamed.csv", 1000,
                        [](std::size_t number, const std::string& line) {
                          if (number != 1) return line;
                          std::string header = line;
                          return header.replace(header.find(",qd4,"), 5, ",dq4,");
                        }),
                "misnamed.csv:1: missing column qd4 (is 'dq4' meant?)");
  expectFailure(variant("missing.csv", 1000,
                        [](std::size_t number, const std::string& line) {
                          if (number != 1) return line;
                          std::string header = line;
                          return header.replace(header.find(",tau2,"), 6, ",torque,");
                        }),
                "missing.csv:1: missing column tau2");
}

TEST_F(IdentifyFrictionCli, TooFewRowsIsAnError) {
  expectFailure(variant("short.csv", 60, [](std::size_t, const std::string& l) { return l; }),
                "short.csv: only ");
}

TEST_F(IdentifyFrictionCli, TimeGoingBackIsAnErrorRepeatsAreNot) {
  expectFailure(variant("back.csv", 3000,
                        [](std::size_t number, const std::string& line) {
                          if (number != 2500) return line;
                          std::string row = "0.5";  // values unlike any other row's
                          for (int f = 0; f < 22; ++f) row += ",0.125";
                          return row;
                        }),
                "back.csv:2500: time goes back: t = 0.5 after t = ");
}

TEST_F(IdentifyFrictionCli, NanNamesRowAndColumn) {
  expectFailure(variant("nan.csv", 3000,
                        [](std::size_t number, const std::string& line) {
                          if (number != 1234) return line;
                          std::string edited = line;
                          std::size_t start = 0;
                          for (int commas = 0; commas < 16; ++commas)
                            start = edited.find(',', start) + 1;
                          return edited.replace(start, edited.find(',', start) - start, "NaN");
                        }),
                "nan.csv:1234: column 'tau2' (field 17) is NaN");
}

TEST_F(IdentifyFrictionCli, JointCountMustMatchTheRobot) {
  // The 7-joint FR3 log given as a 6-joint log: drop q7, qd7 and tau7.
  const std::string path = variant("six.csv", 1000, [](std::size_t, const std::string& line) {
    std::vector<std::string> fields;
    std::stringstream stream(line);
    for (std::string field; std::getline(stream, field, ',');) fields.push_back(field);
    std::string out;
    for (std::size_t f = 0; f < fields.size(); ++f)
      if (f != 7 && f != 14 && f != 21) out += (out.empty() ? "" : ",") + fields[f];
    return out;
  });
  expectFailure(path, "six.csv:1: the log has 6 joints (q1..q6), robot 'fr3' has 7");
}

TEST_F(IdentifyFrictionCli, BadOptionsAreUsageErrors) {
  const std::string log = dir_->file("fr3.csv");
  EXPECT_EQ(crisp("identify-friction " + log + " --robot fr3 --joints 0,9", *dir_).exit_code, 2);
  EXPECT_EQ(
      crisp("identify-friction " + log + " --robot fr3 --train-fraction 1.5", *dir_).exit_code, 2);
  EXPECT_EQ(crisp("identify-friction " + log + " --robot fr3 --model coulomb", *dir_).exit_code, 2);
  EXPECT_EQ(
      crisp("identify-friction " + dir_->file("absent.csv") + " --robot fr3", *dir_).exit_code, 2);
  const CommandResult preset =
      crisp("identify-friction " + log + " --robot fr3 --evaluate no_such_preset", *dir_);
  EXPECT_EQ(preset.exit_code, 1);
  EXPECT_NE(preset.err.find("--evaluate: no file 'no_such_preset'"), std::string::npos)
      << preset.err;
}

}  // namespace
}  // namespace crisp
