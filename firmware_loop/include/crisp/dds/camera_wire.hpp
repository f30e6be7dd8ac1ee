#pragma once
// Cameras on the wire, in the convention of the ROS 2 RealSense and USB camera drivers that
// crisp_py's Camera reads (crisp-topics(1)):
//
//   <ns>/camera/<name>/color/image_rect_raw   sensor_msgs/Image, rgb8 here (a driver's bgr8,
//                                             rgba8, bgra8, mono8 are read too)
//   <ns>/camera/<name>/color/image_rect_raw/compressed   sensor_msgs/CompressedImage (jpeg,
//                                             png), image_transport's name for the same stream
//   <ns>/camera/<name>/color/camera_info      sensor_msgs/CameraInfo, one per image, same stamp
//
// A simulated camera's intrinsics come from its MJCF <camera>: MuJoCo renders a pinhole of
// vertical field of view fovy with square pixels and the principal point at the image centre,
// so fy = h / 2 / tan(fovy / 2), fx = fy, cx = w / 2, cy = h / 2, no distortion.
#include <array>
#include <cstdint>
#include <string>

#include "crisp/dds/endpoint.hpp"
#include "crisp/dds/ros_values.hpp"

namespace crisp::dds {

// The topics of camera `name` (relative: under the participant's namespace).
std::string cameraImageTopic(const std::string& name);
std::string cameraCompressedTopic(const std::string& image_topic);  // image_topic + /compressed
std::string cameraInfoTopic(const std::string& name);
// The frame the images are in: <name>_color_optical_frame, as a RealSense driver names it.
std::string cameraFrameId(const std::string& name);

struct CameraIntrinsics {
  int width = 0;
  int height = 0;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
};
// A pinhole of vertical field of view fovy_deg (MuJoCo's <camera fovy>, degrees) at this size.
CameraIntrinsics pinholeIntrinsics(int width, int height, double fovy_deg);

// Writes an rgb8 image (height x width x 3 bytes, rows from the top, step = 3 width) without
// copying the pixels; false if DDS refused it.
bool writeRgbImage(Writer<ImageMsg>& writer, const Stamp& stamp, const std::string& frame_id,
                   int width, int height, const std::uint8_t* rgb);
// Writes the CameraInfo of these intrinsics: plumb_bob with zero distortion, K, R = identity,
// P = [K | 0], no binning, the whole image as the region of interest.
bool writeCameraInfo(Writer<CameraInfoMsg>& writer, const Stamp& stamp, const std::string& frame_id,
                     const CameraIntrinsics& intrinsics);

}  // namespace crisp::dds
