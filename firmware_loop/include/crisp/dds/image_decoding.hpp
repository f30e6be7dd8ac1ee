#pragma once
// A camera driver's image as RGB pixels: sensor_msgs/Image in the 8-bit encodings drivers
// publish (rgb8, bgr8, rgba8, bgra8, mono8; any row step), and sensor_msgs/CompressedImage
// holding a JPEG (libjpeg) or a PNG (libpng), recognised by its signature whatever the format
// string says. Then resized to the size an episode stores (bilinear).
#include <cstdint>
#include <string>
#include <vector>

#include "crisp/dds/message_types.hpp"

namespace crisp::dds {

struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  // height x width x 3, rows from the top
};

// Each returns "" and fills out, or says what is wrong with the message (the encoding, the
// sizes, the compressed data).
std::string decodeImage(const ImageMsg& message, RgbImage& out);
std::string decodeCompressedImage(const CompressedImageMsg& message, RgbImage& out);

// Writes `in` resized to width x height into out (3 width height bytes): a copy at the same
// size, else bilinear samples at the pixel centres.
void resizeRgb(const RgbImage& in, int width, int height, std::uint8_t* out);

}  // namespace crisp::dds
