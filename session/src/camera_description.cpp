#include "crisp/session/camera_description.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "crisp/session/spec_error.hpp"
#include "preset_keys.hpp"

namespace crisp::session {
namespace {

using detail::optional;
using detail::presetError;
using detail::required;

const std::set<std::string> kCameraKeys = {"name", "width", "height", "fps"};

bool validSide(int side) { return side > 0 && side <= kMaxCameraSide; }

std::string knownCameras(const std::vector<CameraDescription>& cameras) {
  std::string names;
  for (const CameraDescription& c : cameras) names += (names.empty() ? "" : ", ") + c.name;
  return names.empty() ? "none" : names;
}

// "WIDTHxHEIGHT": both sides, or false.
bool parseSize(const std::string& text, int& width, int& height) {
  const std::size_t x = text.find('x');
  if (x == std::string::npos || x == 0 || x + 1 == text.size()) return false;
  for (std::size_t i = 0; i < text.size(); ++i)
    if (i != x && (text[i] < '0' || text[i] > '9')) return false;
  if (x > 5 || text.size() - x - 1 > 5) return false;  // keeps stoi in range
  width = std::stoi(text.substr(0, x));
  height = std::stoi(text.substr(x + 1));
  return true;
}

}  // namespace

std::vector<CameraDescription> parseCameraDescriptions(const YAML::Node& node,
                                                       const std::string& file) {
  if (!node.IsSequence())
    presetError(file, node,
                "key 'cameras' must be a list of cameras ({name, width, height, fps} each)");
  std::vector<CameraDescription> cameras;
  std::set<std::string> names;
  for (const YAML::Node& entry : node) {
    if (!entry.IsMap())
      presetError(file, entry, "each entry of 'cameras' must be a map {name, width, height, fps}");
    for (const auto& item : entry) {
      const std::string key = item.first.as<std::string>();
      if (kCameraKeys.count(key) == 0)
        presetError(file, item.first,
                    "unknown key 'cameras." + key + "' (known: name, width, height, fps)");
    }
    CameraDescription camera;
    camera.name = required<std::string>(entry, file, "name", "the name of a <camera> in the MJCF");
    if (camera.name.empty() || camera.name.find(':') != std::string::npos)
      presetError(
          file, entry["name"],
          "key 'cameras.name' must be a non-empty name without ':' (got '" + camera.name + "')");
    if (!names.insert(camera.name).second)
      presetError(file, entry["name"], "camera '" + camera.name + "' is listed twice");
    const char* side = "a number of pixels (1 to 4096)";
    camera.width = optional<int>(entry, file, "width", side, kDefaultCameraWidth);
    camera.height = optional<int>(entry, file, "height", side, kDefaultCameraHeight);
    if (!validSide(camera.width))
      presetError(file, entry["width"], std::string("key 'cameras.width' must be ") + side);
    if (!validSide(camera.height))
      presetError(file, entry["height"], std::string("key 'cameras.height' must be ") + side);
    camera.fps = optional<double>(entry, file, "fps", "frames per second (> 0)", kDefaultCameraFps);
    if (!(camera.fps > 0.0) || !std::isfinite(camera.fps))
      presetError(file, entry["fps"], "key 'cameras.fps' must be frames per second (> 0)");
    cameras.push_back(camera);
  }
  return cameras;
}

bool parseImageSize(const std::string& text, int& width, int& height) {
  return parseSize(text, width, height) && validSide(width) && validSide(height);
}

std::vector<CameraDescription> chooseCameras(const std::vector<CameraDescription>& available,
                                             const std::vector<std::string>& specs,
                                             const std::string& robot, const std::string& option) {
  std::vector<CameraDescription> chosen;
  std::set<std::string> taken;
  for (const std::string& spec : specs) {
    const std::size_t colon = spec.find(':');
    const std::string name = spec.substr(0, colon);
    const CameraDescription* found = nullptr;
    for (const CameraDescription& c : available)
      if (c.name == name) found = &c;
    if (found == nullptr)
      throw SpecError(option + " " + spec + ": robot '" + robot + "' has no camera '" + name +
                      "' (its cameras: " + knownCameras(available) + ")");
    if (!taken.insert(name).second)
      throw SpecError(option + " " + spec + ": camera '" + name + "' is chosen twice");
    CameraDescription camera = *found;
    if (colon != std::string::npos) {
      int width = 0, height = 0;
      if (!parseSize(spec.substr(colon + 1), width, height) || !validSide(width) ||
          !validSide(height))
        throw SpecError(option + " " + spec +
                        ": expected NAME or NAME:WIDTHxHEIGHT with sides of 1 to 4096 pixels "
                        "(e.g. " +
                        name + ":224x224)");
      camera.width = width;
      camera.height = height;
    }
    chosen.push_back(camera);
  }
  return chosen;
}

std::vector<WireCameraChoice> chooseWireCameras(const std::vector<std::string>& specs) {
  std::vector<WireCameraChoice> chosen;
  std::set<std::string> taken;
  const auto nameCharacter = [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
  };
  for (const std::string& spec : specs) {
    const auto bad = [&spec](const std::string& what) {
      return SpecError("--wire-camera " + spec + ": " + what +
                       " (expected NAME[:WIDTHxHEIGHT][=TOPIC], e.g. wrist:224x224 or "
                       "wrist=/camera/wrist/color/image_rect_raw)");
    };
    const std::size_t equals = spec.find('=');
    const std::string camera = spec.substr(0, equals);
    const std::size_t colon = camera.find(':');
    WireCameraChoice choice;
    choice.name = camera.substr(0, colon);
    if (choice.name.empty() || !std::all_of(choice.name.begin(), choice.name.end(), nameCharacter))
      throw bad("the name must be letters, digits and _");
    if (colon != std::string::npos &&
        (!parseSize(camera.substr(colon + 1), choice.width, choice.height) ||
         !validSide(choice.width) || !validSide(choice.height)))
      throw bad("the size must be WIDTHxHEIGHT with sides of 1 to 4096 pixels");
    if (equals != std::string::npos) {
      choice.topic = spec.substr(equals + 1);
      const bool valid = !choice.topic.empty() && choice.topic.back() != '/' &&
                         std::all_of(choice.topic.begin(), choice.topic.end(),
                                     [&](char c) { return nameCharacter(c) || c == '/'; }) &&
                         choice.topic.find("//") == std::string::npos;
      if (!valid) throw bad("the topic must be a ROS 2 name (letters, digits, _ and /)");
    } else {
      choice.topic = "camera/" + choice.name + "/color/image_rect_raw";
    }
    if (!taken.insert(choice.name).second)
      throw bad("camera '" + choice.name + "' is chosen twice");
    chosen.push_back(choice);
  }
  return chosen;
}

}  // namespace crisp::session
