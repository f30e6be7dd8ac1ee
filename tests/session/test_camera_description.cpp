// The cameras of a robot preset (cameras:) and a run's choice of them (--camera).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "crisp/session/camera_description.hpp"
#include "crisp/session/robot_catalog.hpp"
#include "crisp/session/spec_error.hpp"

namespace crisp::session {
namespace {

using ::testing::HasSubstr;

std::string parseError(const std::string& yaml) {
  try {
    parseCameraDescriptions(YAML::Load(yaml), "robot.yaml");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "no error";
}

std::string chooseError(const std::vector<std::string>& specs) {
  const std::vector<CameraDescription> available = {{"wrist", 224, 224, 30.0}};
  try {
    chooseCameras(available, specs, "fr3");
  } catch (const SpecError& e) {
    return e.what();
  }
  return "no error";
}

TEST(CameraDescription, GivenFiguresAndDefaults) {
  const auto cameras = parseCameraDescriptions(
      YAML::Load("[{name: wrist, width: 160, height: 120, fps: 15}, {name: front}]"), "r.yaml");
  ASSERT_EQ(cameras.size(), 2u);
  EXPECT_EQ(cameras[0].name, "wrist");
  EXPECT_EQ(cameras[0].width, 160);
  EXPECT_EQ(cameras[0].height, 120);
  EXPECT_EQ(cameras[0].fps, 15.0);
  EXPECT_EQ(cameras[1].width, kDefaultCameraWidth);
  EXPECT_EQ(cameras[1].height, kDefaultCameraHeight);
  EXPECT_EQ(cameras[1].fps, kDefaultCameraFps);
}

TEST(CameraDescription, BadEntriesNameTheFileLineAndKey) {
  EXPECT_THAT(parseError("{name: wrist}"), HasSubstr("key 'cameras' must be a list"));
  EXPECT_THAT(parseError("- {width: 3}"), HasSubstr("robot.yaml:1: missing key 'name'"));
  EXPECT_THAT(parseError("- {name: a}\n- {name: a}"),
              HasSubstr("robot.yaml:2: camera 'a' is listed twice"));
  EXPECT_THAT(parseError("- {name: a, width: 0}"), HasSubstr("'cameras.width' must be"));
  EXPECT_THAT(parseError("- {name: a, height: 5000}"), HasSubstr("'cameras.height' must be"));
  EXPECT_THAT(parseError("- {name: a, fps: -1}"), HasSubstr("'cameras.fps' must be"));
  EXPECT_THAT(parseError("- {name: a, size: 3}"), HasSubstr("unknown key 'cameras.size'"));
  EXPECT_THAT(parseError("- {name: 'a:b'}"), HasSubstr("without ':'"));
}

TEST(CameraDescription, ChoiceKeepsOrderAndTakesTheSizeGiven) {
  const std::vector<CameraDescription> available = {{"wrist", 224, 224, 30.0},
                                                    {"front", 640, 480, 15.0}};
  const auto chosen = chooseCameras(available, {"front:64x48", "wrist"}, "fr3");
  ASSERT_EQ(chosen.size(), 2u);
  EXPECT_EQ(chosen[0].name, "front");
  EXPECT_EQ(chosen[0].width, 64);
  EXPECT_EQ(chosen[0].height, 48);
  EXPECT_EQ(chosen[0].fps, 15.0);
  EXPECT_EQ(chosen[1].width, 224);
  EXPECT_TRUE(chooseCameras(available, {}, "fr3").empty());
}

TEST(CameraDescription, BadChoicesNameTheOptionAndTheCamerasThere) {
  EXPECT_THAT(chooseError({"eye"}),
              HasSubstr("--camera eye: robot 'fr3' has no camera 'eye' (its cameras: wrist)"));
  EXPECT_THAT(chooseError({"wrist", "wrist:64x48"}), HasSubstr("chosen twice"));
  for (const char* bad : {"wrist:64", "wrist:x48", "wrist:64x", "wrist:0x48", "wrist:64x48x2",
                          "wrist:-1x4", "wrist:99999999x4"})
    EXPECT_THAT(chooseError({bad}), HasSubstr("expected NAME or NAME:WIDTHxHEIGHT")) << bad;
}

TEST(CameraDescription, TheFrankaArmsHaveAWristAndFixedCameras) {
  setDataDirectoryOverride(CRISP_DATA_DIR);
  for (const char* robot : {"fr3", "panda"}) {
    const RobotDescription description = loadRobotDescription(robot);
    std::vector<std::string> names;
    for (const CameraDescription& c : description.cameras) names.push_back(c.name);
    EXPECT_THAT(names, ::testing::ElementsAre("wrist", "front", "side")) << robot;
  }
}

}  // namespace
}  // namespace crisp::session
