#pragma once
// A robot's cameras as its robot preset declares them (the `cameras:` list, crisp-presets(5)):
// the name of a <camera> in its MJCF, the image size and the frame rate. And the choice of a
// run (--camera NAME[:WIDTHxHEIGHT], repeatable): which of them are rendered, at which size.
#include <string>
#include <vector>

namespace YAML {
class Node;
}

namespace crisp::session {

// A RealSense colour stream's defaults, for a camera whose preset entry gives no size or rate.
inline constexpr int kDefaultCameraWidth = 640;
inline constexpr int kDefaultCameraHeight = 480;
inline constexpr double kDefaultCameraFps = 30.0;
// The largest side a camera may have (MuJoCo's offscreen buffer is sized for it).
inline constexpr int kMaxCameraSide = 4096;

struct CameraDescription {
  std::string name;  // the MJCF's <camera name=...>
  int width = kDefaultCameraWidth;
  int height = kDefaultCameraHeight;
  double fps = kDefaultCameraFps;
};

// Reads a `cameras:` list of the robot preset `file`. Throws std::runtime_error naming the
// file, the line and the key.
std::vector<CameraDescription> parseCameraDescriptions(const YAML::Node& node,
                                                       const std::string& file);

// "WIDTHxHEIGHT" with sides of 1 to kMaxCameraSide pixels (--camera NAME:..., --image-size).
bool parseImageSize(const std::string& text, int& width, int& height);

// The cameras a run renders: one per --camera spec (NAME or NAME:WIDTHxHEIGHT), in the order
// given, from the robot's own (`robot` names it in errors). Throws SpecError naming the option
// (--camera, or --video-camera) and the cameras the robot has.
std::vector<CameraDescription> chooseCameras(const std::vector<CameraDescription>& available,
                                             const std::vector<std::string>& specs,
                                             const std::string& robot,
                                             const std::string& option = "--camera");

// A camera on the wire (crisp record --wire-camera NAME[:WIDTHxHEIGHT][=TOPIC], repeatable): a
// ROS 2 camera driver's images recorded as obs/<NAME>_image.
struct WireCameraChoice {
  std::string name;
  int width = 0;  // 0 with height 0: the size of the camera's first image
  int height = 0;
  // The ROS 2 topic of its sensor_msgs/Image (TOPIC/compressed: its CompressedImage), relative
  // to the namespace unless it starts with /; default camera/<NAME>/color/image_rect_raw.
  std::string topic;
};

// Throws SpecError naming --wire-camera and what was expected (a name of letters, digits and
// _, a size of 1 to 4096 pixels a side, a topic of ROS 2 name characters), or a name chosen
// twice.
std::vector<WireCameraChoice> chooseWireCameras(const std::vector<std::string>& specs);

}  // namespace crisp::session
