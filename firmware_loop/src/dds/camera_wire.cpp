#include "crisp/dds/camera_wire.hpp"

#include <cmath>

namespace crisp::dds {

std::string cameraImageTopic(const std::string& name) {
  return "camera/" + name + "/color/image_rect_raw";
}
std::string cameraCompressedTopic(const std::string& image_topic) {
  return image_topic + "/compressed";
}
std::string cameraInfoTopic(const std::string& name) {
  return "camera/" + name + "/color/camera_info";
}
std::string cameraFrameId(const std::string& name) { return name + "_color_optical_frame"; }

CameraIntrinsics pinholeIntrinsics(int width, int height, double fovy_deg) {
  constexpr double kPi = 3.14159265358979323846;
  CameraIntrinsics k;
  k.width = width;
  k.height = height;
  k.fy = 0.5 * height / std::tan(0.5 * fovy_deg * kPi / 180.0);
  k.fx = k.fy;
  k.cx = 0.5 * width;
  k.cy = 0.5 * height;
  return k;
}

namespace {

void fillCameraHeader(std_msgs_msg_dds__Header_& header, const Stamp& stamp,
                      const std::string& frame_id) {
  header.stamp.sec = stamp.sec;
  header.stamp.nanosec = stamp.nanosec;
  header.frame_id = const_cast<char*>(frame_id.c_str());
}

}  // namespace

bool writeRgbImage(Writer<ImageMsg>& writer, const Stamp& stamp, const std::string& frame_id,
                   int width, int height, const std::uint8_t* rgb) {
  static char kRgb8[] = "rgb8";
  ImageMsg message{};
  fillCameraHeader(message.header, stamp, frame_id);
  message.height = static_cast<std::uint32_t>(height);
  message.width = static_cast<std::uint32_t>(width);
  message.encoding = kRgb8;
  message.is_bigendian = 0;
  message.step = static_cast<std::uint32_t>(3 * width);
  const auto bytes = static_cast<std::uint32_t>(3 * width * height);
  message.data._length = message.data._maximum = bytes;
  message.data._buffer = const_cast<std::uint8_t*>(rgb);
  message.data._release = false;
  return writer.write(message);
}

bool writeCameraInfo(Writer<CameraInfoMsg>& writer, const Stamp& stamp, const std::string& frame_id,
                     const CameraIntrinsics& k) {
  static char kPlumbBob[] = "plumb_bob";
  CameraInfoMsg message{};
  fillCameraHeader(message.header, stamp, frame_id);
  message.height = static_cast<std::uint32_t>(k.height);
  message.width = static_cast<std::uint32_t>(k.width);
  message.distortion_model = kPlumbBob;
  double distortion[5] = {0, 0, 0, 0, 0};
  message.d._length = message.d._maximum = 5;
  message.d._buffer = distortion;
  message.d._release = false;
  const double kk[9] = {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1};
  const double r[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const double p[12] = {k.fx, 0, k.cx, 0, 0, k.fy, k.cy, 0, 0, 0, 1, 0};
  for (int i = 0; i < 9; ++i) message.k[i] = kk[i];
  for (int i = 0; i < 9; ++i) message.r[i] = r[i];
  for (int i = 0; i < 12; ++i) message.p[i] = p[i];
  message.roi = {0, 0, 0, 0, false};  // all zeros: the full image (REP 104)
  return writer.write(message);
}

}  // namespace crisp::dds
