// Scripted and streamed targets: the CSV's accepted shapes and its error messages, the
// sample-and-hold lookup, the demo patterns and the JSON-lines reader.
#include <gtest/gtest.h>

#include "crisp/algorithms/algorithms.hpp"
#include "crisp/algorithms/lie.hpp"
#include "crisp/loop/control_loop.hpp"
#include "crisp/loop/target_schedule.hpp"
#include "crisp/loop/target_stream.hpp"
#include "loop_test_support.hpp"

namespace crisp::loop {
namespace {

const Model& fr3() {
  static const Model model = test::loadFr3();
  return model;
}

std::string errorOf(const std::string& text) {
  try {
    parseTargetCsv(text, "targets.csv", fr3());
  } catch (const TargetError& e) {
    return e.what();
  }
  return "";
}

TEST(TargetCsv, PosesJointsAndBothWithCommentsAndBlankLines) {
  const TargetSchedule poses = parseTargetCsv(
      "# a comment\nt, x, y, z, qx, qy, qz, qw\n\n0,0.3,0,0.5,1,0,0,0\n0.5,0.3,0.1,0.5,0,1,0,0\r\n",
      "p.csv", fr3());
  ASSERT_EQ(poses.samples().size(), 2u);
  EXPECT_TRUE(poses.samples()[1].has_pose);
  EXPECT_FALSE(poses.hasJointTargets());
  EXPECT_NEAR(poses.samples()[1].pose.translation.y(), 0.1, 1e-15);
  // qx = 1 (x y z w): a half turn about x.
  EXPECT_NEAR(poses.samples()[0].pose.rotation(1, 1), -1.0, 1e-12);
  EXPECT_DOUBLE_EQ(poses.lastTime(), 0.5);

  const TargetSchedule joints =
      parseTargetCsv("t,q1,q2,q3,q4,q5,q6,q7\n1,0,-0.785,0,-2.356,0,1.571,0.785\n", "j.csv", fr3());
  ASSERT_EQ(joints.samples().size(), 1u);
  const ScheduledTarget& j = joints.samples()[0];
  EXPECT_TRUE(j.has_joint);
  // The pose target follows the joints: their forward kinematics.
  ASSERT_TRUE(j.has_pose);
  Data data(fr3());
  const Transform fk = framePose(fr3(), data, j.q, fr3().end_effector);
  EXPECT_LT((fk.translation - j.pose.translation).norm(), 1e-12);

  const TargetSchedule both = parseTargetCsv(
      "t,x,y,z,qx,qy,qz,qw,q1,q2,q3,q4,q5,q6,q7\n0,0.4,0,0.4,1,0,0,0,0,-0.785,0,-2.356,0,1.571,0."
      "785\n",
      "b.csv", fr3());
  EXPECT_NEAR(both.samples()[0].pose.translation.x(), 0.4, 1e-15);  // given, not FK
  EXPECT_TRUE(both.samples()[0].has_joint);
}

TEST(TargetCsv, ErrorsNameTheFileLineAndColumn) {
  EXPECT_EQ(errorOf("t,x,y,z,qx,qy,qz,qw\n0,0.3,abc,0.5,1,0,0,0\n"),
            "targets.csv:2: column 3 (y): 'abc' is not a number");
  EXPECT_EQ(errorOf("t,x,y,z,qx,qy,qz,qw\n0,0.3,0,0.5,1,0,0,0\n1,inf,0,0.5,1,0,0,0\n"),
            "targets.csv:3: column 2 (x): 'inf' is not finite (NaN or Inf)");
  EXPECT_NE(errorOf("t,x,y,z,qx,qy,qz,qw\n0,0.3,0,0.5,1,0,0\n")
                .find("targets.csv:2: 7 values, the header has 8 columns"),
            std::string::npos);
  EXPECT_NE(errorOf("t,x,y,z,qx,qy,qz,qw\n1,0.3,0,0.5,1,0,0,0\n0.5,0.3,0,0.5,1,0,0,0\n")
                .find("targets.csv:3: column 1 (t): 0.5 s is before"),
            std::string::npos);
  EXPECT_NE(errorOf("t,x,y,z,qx,qy,qz,qw\n0,0.3,0,0.5,0.5,0,0,0\n").find("quaternion norm 0.5"),
            std::string::npos);
  EXPECT_NE(errorOf("t,q1,q2,q3,q4,q5,q6\n0,0,0,0,-1,0,1\n").find("the robot has 7 joints"),
            std::string::npos);
  EXPECT_NE(errorOf("t,px,y\n").find("column 2 is 'px'"), std::string::npos);
  EXPECT_NE(errorOf("t,q1,q2,q3,q4,q5,q6,q7\n0,0,0,0,0,0,1.5,0\n")
                .find("targets.csv:2: column 5 (q4): 0 is outside joint 4 (fr3_joint4)'s limits"),
            std::string::npos);
  EXPECT_NE(errorOf("").find("empty file"), std::string::npos);
  EXPECT_NE(errorOf("t,x,y,z,qx,qy,qz,qw\n").find("no targets"), std::string::npos);
  EXPECT_THROW(loadTargetCsv("/nonexistent/targets.csv", fr3()), TargetError);
}

TEST(TargetCsv, HexadecimalNumbersAreRefused) {
  // strtod read "0x1" as 1: a target at 1 s, or 1 m.
  EXPECT_EQ(errorOf("t,x,y,z,qx,qy,qz,qw\n0x1,0.3,0,0.5,1,0,0,0\n"),
            "targets.csv:2: column 1 (t): '0x1' is not a decimal number (hexadecimal is not read)");
  EXPECT_EQ(errorOf("t,x,y,z,qx,qy,qz,qw\n0,0X1p-2,0,0.5,1,0,0,0\n"),
            "targets.csv:2: column 2 (x): '0X1p-2' is not a decimal number (hexadecimal is not "
            "read)");
}

TEST(TargetCsv, TimesBeyondAYearAreRefused) {
  // 1e300 s overflowed the run's tick count (undefined behaviour).
  EXPECT_EQ(errorOf("t,x,y,z,qx,qy,qz,qw\n0,0.3,0,0.5,1,0,0,0\n1e300,0.3,0,0.5,1,0,0,0\n"),
            "targets.csv:3: column 1 (t): 1e300 s is beyond a year (31536000 s), the longest run "
            "crisp counts ticks for");
  EXPECT_EQ(errorOf("t,x,y,z,qx,qy,qz,qw\n31536000,0.3,0,0.5,1,0,0,0\n"), "");
}

TEST(TargetCsv, AByteOrderMarkAtTheStartIsSkipped) {
  const TargetSchedule poses =
      parseTargetCsv("\xEF\xBB\xBFt,x,y,z,qx,qy,qz,qw\n0,0.3,0,0.5,1,0,0,0\n", "bom.csv", fr3());
  EXPECT_EQ(poses.samples().size(), 1u);
  // Elsewhere it is not a number.
  EXPECT_EQ(errorOf("t,x,y,z,qx,qy,qz,qw\n0,\xEF\xBB\xBF"
                    "0.3,0,0.5,1,0,0,0\n"),
            "targets.csv:2: column 2 (x): '\xEF\xBB\xBF"
            "0.3' is not a number");
}

TEST(TargetCsv, ALineLongerThan64KiBIsRefusedNamingIt) {
  // Was read whole: a 100 MB row under a memory limit ended the script there, silently.
  const std::string comment = "#" + std::string(1 << 20, 'x') + "\n";
  EXPECT_EQ(errorOf("t,x,y,z,qx,qy,qz,qw\n" + comment + "0,0.3,0,0.5,1,0,0,0\n"),
            "targets.csv:2: the line is longer than 65536 bytes; a target row is t and at most 19 "
            "numbers");
  const std::string longest = "#" + std::string((1 << 16) - 1, 'x') + "\n";
  EXPECT_EQ(errorOf("t,x,y,z,qx,qy,qz,qw\n" + longest + "0,0.3,0,0.5,1,0,0,0\n"), "");
}

TEST(TargetCsv, AFileThatCannotBeReadIsAnError) {
  // A directory opens, then every read fails: it was an "empty file".
  const std::string message = [] {
    try {
      loadTargetCsv(testing::TempDir(), fr3());
    } catch (const TargetError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  }();
  EXPECT_NE(message.find(": reading the file failed; no target after line 0 was read"),
            std::string::npos)
      << message;
}

TEST(TargetSchedule, SampleAndHoldWithRepetition) {
  std::vector<ScheduledTarget> samples(3);
  samples[0].t = 0.5;
  samples[1].t = 1.0;
  samples[2].t = 2.0;
  const TargetSchedule once(samples);
  std::size_t cursor = 0;
  EXPECT_EQ(once.at(0.2, cursor), nullptr);  // before the first sample
  EXPECT_EQ(once.at(0.5, cursor), &once.samples()[0]);
  EXPECT_EQ(once.at(0.99, cursor), &once.samples()[0]);
  EXPECT_EQ(once.at(1.0, cursor), &once.samples()[1]);
  EXPECT_EQ(once.at(50.0, cursor), &once.samples()[2]);  // the last one is held
  const TargetSchedule looped(samples, 3.0);
  cursor = 0;
  EXPECT_EQ(looped.at(2.5, cursor), &looped.samples()[2]);
  EXPECT_EQ(looped.at(3.2, cursor), nullptr);  // 0.2 into the second round
  EXPECT_EQ(looped.at(4.1, cursor), &looped.samples()[1]);
  EXPECT_DOUBLE_EQ(looped.lastTime(), 0.0);
  samples[2].t = 0.1;
  EXPECT_THROW(TargetSchedule{samples}, TargetError);
}

TEST(DemoTargets, PatternsStartAtTheStartPoseAndStayClose) {
  Data data(fr3());
  const Transform start = framePose(fr3(), data, test::fr3Home(), fr3().end_effector);
  for (const std::string& name : demoNames()) {
    const TargetSchedule s = demoSchedule(name, start, 10.0);
    ASSERT_FALSE(s.empty()) << name;
    EXPECT_GT(s.repeatPeriod(), 0.0) << name;
    EXPECT_LT((s.samples()[0].pose.translation - start.translation).norm(), 1e-12) << name;
    double farthest = 0.0;
    for (const ScheduledTarget& t : s.samples())
      farthest = std::max(farthest, (t.pose.translation - start.translation).norm());
    EXPECT_GT(farthest, 0.04) << name;  // it moves
    EXPECT_LT(farthest, 0.11) << name;  // within the error clip of the presets
  }
  const TargetSchedule eight = demoSchedule("figure-eight", start, 10.0);
  EXPECT_EQ(eight.samples().size(), 80u);  // 8 s at 10 Hz
  EXPECT_NEAR(eight.samples()[1].t, 0.1, 1e-15);
  const TargetSchedule step = demoSchedule("step", start, 10.0);
  EXPECT_NEAR(so3Log(step.samples()[1].pose.rotation * start.rotation.transpose()).norm(), 0.2,
              1e-12);
  EXPECT_THROW(demoSchedule("spiral", start, 10.0), TargetError);
  EXPECT_THROW(demoSchedule("circle", start, 0.0), TargetError);
}

struct StreamFixture {
  Model model = test::loadFr3();
  test::FakeBackend backend{7};
  test::FakeLaw law{7};
  LoopConfig config;
  ControlLoop loop{model, backend, law, config};
  std::vector<std::pair<std::string, std::string>> parameters;
  TargetStream stream{-1, "stdin", loop, [this](const TargetStream::ParameterChanges& changes) {
                        for (const auto& [k, v] : changes)
                          if (k == "task.k_pos_x" && v == "-1") return std::string("out of range");
                        parameters.insert(parameters.end(), changes.begin(), changes.end());
                        return std::string();
                      }};
};

TEST(TargetStream, ValidLinesPublishAndInvalidOnesNameTheLine) {
  StreamFixture f;
  EXPECT_EQ(f.stream.handleLine(R"({"pose": [0.3, 0, 0.5, 1, 0, 0, 0]})", 1), "");
  EXPECT_EQ(
      f.stream.handleLine(R"({"q": [0, -0.7, 0, -2.3, 0, 1.6, 0.8], "qd": [0,0,0,0,0,0,0]})", 2),
      "");
  EXPECT_EQ(f.stream.handleLine(R"({"wrench": [0, 0, 1, 0, 0, 0], "stiffness": [1,1,1,1,1,1]})", 3),
            "");
  EXPECT_EQ(f.stream.handleLine(R"({"parameters": {"task.k_pos_x": 800}})", 4), "");
  ASSERT_EQ(f.parameters.size(), 1u);
  EXPECT_EQ(f.parameters[0].second, "800");
  const auto fails = [&](const std::string& line, const std::string& part) {
    const std::string error = f.stream.handleLine(line, 7);
    EXPECT_EQ(error.rfind("stdin:7: ", 0), 0u) << error;
    EXPECT_NE(error.find(part), std::string::npos) << error;
  };
  fails(R"({"pose": [0.3, NaN, 0.5, 1, 0, 0, 0]})", "not valid JSON");
  fails(R"({"pose": [0.3, 0.5, 1, 0, 0, 0]})", "\"pose\" must be an array of 7 numbers");
  fails(R"({"pose": [0.3, "a", 0.5, 1, 0, 0, 0]})", "\"pose\"[1] is not a number");
  fails(R"({"pose": [0.3, 0, 0.5, 2, 0, 0, 0]})", "quaternion norm");
  fails(R"({"q": [0, 0, 0, 0, 0, 0, 0]})", "outside joint 4");
  fails(R"({"qd": [0, 0, 0, 0, 0, 0, 0]})", "needs \"q\"");
  fails(R"({"speed": 3})", "unknown key \"speed\"");
  fails(R"([1, 2])", "expected a JSON object");
  fails(R"({"stiffness": [1, 1, 1, -1, 1, 1]})", ">= 0");
  // A refused parameter change is not an invalid line (the run goes on): see test_hard_limits.
  EXPECT_EQ(f.stream.handleLine(R"({"parameters": {"task.k_pos_x": -1}})", 8), "");
  EXPECT_EQ(f.stream.parameterRefusals(), 1u);
  ASSERT_EQ(f.stream.refusals().size(), 1u);
  EXPECT_EQ(f.stream.refusals()[0].rfind("stdin:8: parameters refused: out of range", 0), 0u);
  EXPECT_EQ(f.parameters.size(), 1u);
}

TEST(TargetStream, TrajectoryLinesTakeTimedPointsOrAFixedDtAndNameTheBadField) {
  StreamFixture f;
  EXPECT_EQ(
      f.stream.handleLine(
          R"({"trajectory": {"stamp": 0.0, "points": [{"t": 0.0, "pose": [0.3, 0, 0.5, 1, 0, 0, 0]},)"
          R"( {"t": 0.1, "pose": [0.31, 0, 0.5, 1, 0, 0, 0], "twist": [0.1, 0, 0, 0, 0, 0]}]}})",
          1),
      "");
  EXPECT_EQ(f.stream.handleLine(
                R"({"trajectory": {"dt": 0.05, "points": [{"q": [0, -0.7, 0, -2.3, 0, 1.6, 0.8]},)"
                R"( {"q": [0, -0.7, 0, -2.3, 0, 1.6, 0.9], "qd": [0, 0, 0, 0, 0, 0, 0.5]}]}})",
                2),
            "");
  const auto fails = [&](const std::string& line, const std::string& part) {
    const std::string error = f.stream.handleLine(line, 9);
    EXPECT_EQ(error.rfind("stdin:9: \"trajectory\": ", 0), 0u) << error;
    EXPECT_NE(error.find(part), std::string::npos) << error;
  };
  const std::string pose = R"("pose": [0.3, 0, 0.5, 1, 0, 0, 0])";
  fails(R"({"trajectory": {"points": [{"t": 0.2, )" + pose + R"(}, {"t": 0.1, )" + pose + "}]}}",
        "points[1].t: 0.1 s is not after the previous point's 0.2 s");
  fails(R"({"trajectory": {"points": [{)" + pose + "}]}}",
        "points[0]: \"t\" (s after the stamp) is missing");
  fails(R"({"trajectory": {"dt": 0.1, "points": [{"t": 0, )" + pose + "}]}}", "not both");
  fails(R"({"trajectory": {"dt": -1, "points": []}})", "dt must be a time > 0 s");
  fails(R"({"trajectory": {"points": []}})", "points: a trajectory needs at least one point");
  fails(R"({"trajectory": {"points": [{"t": 0, "q": [0, -0.7, 0, -2.3, 0, 1.6, 0.8]}, {"t": 1, )" +
            pose + "}]}}",
        "points[1]: one kind per trajectory");
  fails(R"({"trajectory": {"points": [{"t": 0, "q": [0, 0, 0, 0, 0, 0, 0]}]}})",
        "points[0].q: joint fr3_joint4 = 0 is outside its limits");
  fails(R"({"trajectory": {"points": [{"t": 0, )" + pose + R"(, "gripper": 0.5}]}})",
        "points[0].gripper: this robot has no gripper");
  fails(R"({"trajectory": {"stamp": 50, "points": [{"t": 0, )" + pose + "}]}}",
        "stamp: 50 s is 50 s ahead of the robot's clock");
  fails(R"({"trajectory": {"pts": []}})", "unknown key \"pts\"");
  std::string many = R"({"trajectory": {"dt": 0.01, "points": [)";
  for (int i = 0; i < 65; ++i) many += (i ? ", {" : "{") + pose + "}";
  fails(many + "]}}", "points: 65 points, at most 64 fit a trajectory");
  EXPECT_NE(f.stream
                .handleLine(
                    R"({"trajectory": {"points": [{"t": 0, )" + pose + R"(}]}, )" + pose + "}", 10)
                .find("\"trajectory\" replaces \"pose\" and \"q\""),
            std::string::npos);
}

TEST(TargetStream, ADuplicateKeyIsRefusedNamingIt) {
  // nlohmann kept the last one: the first pose was silently dropped.
  StreamFixture f;
  EXPECT_EQ(f.stream.handleLine(
                R"({"pose": [0.3, 0, 0.5, 1, 0, 0, 0], "pose": [0.4, 0, 0.5, 1, 0, 0, 0]})", 3),
            "stdin:3: duplicate key \"pose\"; give each key once");
  EXPECT_EQ(f.stream.handleLine(R"({"parameters": {"task.k_pos_x": 800, "task.k_pos_x": 900}})", 4),
            "stdin:4: duplicate key \"task.k_pos_x\"; give each key once");
  EXPECT_TRUE(f.parameters.empty());
  // The same key in two objects is two keys.
  EXPECT_EQ(
      f.stream.handleLine(R"({"parameters": {"a.b": 1}, "q": [0, -0.7, 0, -2.3, 0, 1.6, 0.8]})", 5)
          .find("duplicate"),
      std::string::npos);
}

// The original's target_stiffness: 6 values (the diagonal) or 36 (row-major 6x6, symmetric).
TEST(TargetStream, StiffnessTakesTheDiagonalOrASymmetricSixBySixMatrix) {
  StreamFixture f;
  EXPECT_EQ(f.stream.handleLine(R"({"stiffness": [500, 500, 500, 30, 30, 30]})", 1), "");
  std::string matrix = "[";
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) {
      const double v = r == c ? (r < 3 ? 600.0 : 40.0) : (r + c == 5 ? 2.5 : 0.0);
      matrix += (r + c > 0 ? "," : "") + std::to_string(v);
    }
  matrix += "]";
  EXPECT_EQ(f.stream.handleLine(R"({"stiffness": )" + matrix + "}", 2), "");
  const auto fails = [&](const std::string& line, const std::string& part) {
    const std::string error = f.stream.handleLine(line, 3);
    EXPECT_EQ(error.rfind("stdin:3: \"stiffness\"", 0), 0u) << error;
    EXPECT_NE(error.find(part), std::string::npos) << error;
  };
  fails(R"({"stiffness": [1, 2, 3]})", "6 numbers (the diagonal: x y z rx ry rz) or 36");
  fails(R"({"stiffness": [1, 2, 3]})", "got 3");
  std::string asymmetric = matrix;
  asymmetric.replace(asymmetric.find(",0.000000"), 9, ",1.000000");  // (0, 1) but not (1, 0)
  fails(R"({"stiffness": )" + asymmetric + "}", "not symmetric");
  std::string negative = matrix;
  negative.replace(1, 10, "-600.000000");  // (0, 0)
  fails(R"({"stiffness": )" + negative + "}", "diagonal must be >= 0");
  fails(R"({"stiffness": [1, 1, 1, -1, 1, 1]})", "diagonal entry 3 is -1");
}

struct RequestFixture {
  Model model = test::loadFr3();
  test::FakeBackend backend{7};
  test::FakeLaw law{7};
  LoopConfig config;
  ControlLoop loop{model, backend, law, config};
  std::vector<std::string> calls;
  TargetStream stream{-1, "stdin", loop, requests()};

  ParameterRequests requests() {
    ParameterRequests r;
    r.set = [this](const ParameterRequests::Changes& changes) {
      calls.push_back("set " + changes.at(0).first);
      return std::string();
    };
    r.load_file = [this](const std::string& path, const std::string& controller,
                         const std::string& prefix) {
      calls.push_back("load " + path + "|" + controller + "|" + prefix);
      return path == "bad.yaml" ? std::string("bad.yaml:3: task.k_pos_q: unknown key")
                                : std::string();
    };
    r.switch_preset = [this](const std::string& name) {
      calls.push_back("switch " + name);
      return name == "nope" ? std::string("unknown preset 'nope' (known: a, b)") : std::string();
    };
    return r;
  }
};

// {"load_parameters": ...} and {"switch_preset": ...} lines: handed on as they are, a refusal
// counted with its reason (the run goes on), a malformed request an invalid line.
TEST(TargetStream, LoadParametersAndSwitchPresetLines) {
  RequestFixture f;
  EXPECT_EQ(f.stream.handleLine(R"({"load_parameters": "/tmp/a.yaml"})", 1), "");
  EXPECT_EQ(
      f.stream.handleLine(
          R"({"load_parameters": {"path": "b.yaml", "controller": "ci", "joint_prefix": "left_"}})",
          2),
      "");
  EXPECT_EQ(f.stream.handleLine(
                R"({"switch_preset": "joint_control", "pose": [0.3, 0, 0.5, 1, 0, 0, 0]})", 3),
            "");
  EXPECT_EQ(f.stream.handleLine(R"({"load_parameters": "bad.yaml"})", 4), "");
  EXPECT_EQ(f.stream.handleLine(R"({"switch_preset": "nope"})", 5), "");
  EXPECT_EQ(f.calls,
            (std::vector<std::string>{"load /tmp/a.yaml||", "load b.yaml|ci|left_",
                                      "switch joint_control", "load bad.yaml||", "switch nope"}));
  EXPECT_EQ(f.stream.parameterRefusals(), 2u);
  ASSERT_EQ(f.stream.refusals().size(), 2u);
  EXPECT_EQ(f.stream.refusals()[0],
            "stdin:4: load_parameters refused: bad.yaml:3: task.k_pos_q: unknown key; the running "
            "parameters are kept");
  EXPECT_EQ(f.stream.refusals()[1].rfind(
                "stdin:5: switch_preset refused: unknown preset 'nope' (known: a, b)", 0),
            0u);

  const auto fails = [&](const std::string& line, const std::string& part) {
    const std::string error = f.stream.handleLine(line, 9);
    EXPECT_EQ(error.rfind("stdin:9: ", 0), 0u) << error;
    EXPECT_NE(error.find(part), std::string::npos) << error;
  };
  fails(R"({"load_parameters": 3})", "must be a file's path or an object");
  fails(R"({"load_parameters": {"controller": "ci"}})", "needs \"path\"");
  fails(R"({"load_parameters": {"path": "a", "file": "b"}})", "unknown key \"file\"");
  fails(R"({"load_parameters": ""})", "the path is empty");
  fails(R"({"switch_preset": ["a"]})", "must be the name of one of the robot's presets");
  fails(R"({"switch_preset": "a", "load_parameters": "b"})", "give one of");
  fails(R"({"switch_preset": "a", "parameters": {"task.k_pos_x": 1}})", "give one of");
  EXPECT_EQ(f.calls.size(), 5u);  // none of them reached the owner

  // A stream made with a setter alone takes no files and no presets.
  StreamFixture g;
  EXPECT_NE(g.stream.handleLine(R"({"switch_preset": "a"})", 1).find("does not switch presets"),
            std::string::npos);
  EXPECT_NE(
      g.stream.handleLine(R"({"load_parameters": "a"})", 1).find("does not take parameter files"),
      std::string::npos);
}

}  // namespace
}  // namespace crisp::loop
