#include "crisp/dds/image_decoding.hpp"

// clang-format off: jpeglib.h needs stdio.h first
#include <jpeglib.h>
#include <cstdio>
// clang-format on
#include <fmt/core.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <csetjmp>
#include <cstring>

namespace crisp::dds {
namespace {

// The largest side accepted from the wire (a corrupt header must not allocate gigabytes).
constexpr std::uint32_t kMaxSide = 8192;

struct Encoding {
  const char* name;
  int channels;
  int r, g, b;  // byte offsets of red, green, blue within a pixel
};
constexpr Encoding kEncodings[] = {{"rgb8", 3, 0, 1, 2},  {"bgr8", 3, 2, 1, 0},
                                   {"rgba8", 4, 0, 1, 2}, {"bgra8", 4, 2, 1, 0},
                                   {"mono8", 1, 0, 0, 0}, {"8UC3", 3, 2, 1, 0}};

// libjpeg reports errors through longjmp: nothing with a destructor lives between setjmp and
// the calls that may jump.
struct JpegError {
  jpeg_error_mgr manager;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};
void jpegFail(j_common_ptr info) {
  auto* error = reinterpret_cast<JpegError*>(info->err);
  (*info->err->format_message)(info, error->message);
  std::longjmp(error->jump, 1);
}
// libjpeg's warnings (a corrupt stream it decodes anyway) would go to stderr, once per image.
void jpegQuiet(j_common_ptr) {}

std::string decodeJpeg(const std::uint8_t* data, std::size_t size, RgbImage& out) {
  jpeg_decompress_struct info{};
  JpegError error{};
  info.err = jpeg_std_error(&error.manager);
  error.manager.error_exit = jpegFail;
  error.manager.output_message = jpegQuiet;
  if (setjmp(error.jump) != 0) {
    jpeg_destroy_decompress(&info);
    return std::string("JPEG: ") + error.message;
  }
  jpeg_create_decompress(&info);
  jpeg_mem_src(&info, data, static_cast<unsigned long>(size));
  jpeg_read_header(&info, TRUE);
  if (info.image_width == 0 || info.image_height == 0 || info.image_width > kMaxSide ||
      info.image_height > kMaxSide) {
    jpeg_destroy_decompress(&info);
    return "JPEG: image size out of range";
  }
  info.out_color_space = JCS_RGB;
  jpeg_start_decompress(&info);
  out.width = static_cast<int>(info.output_width);
  out.height = static_cast<int>(info.output_height);
  out.pixels.resize(static_cast<std::size_t>(3) * out.width * out.height);
  while (info.output_scanline < info.output_height) {
    JSAMPROW row =
        out.pixels.data() + static_cast<std::size_t>(3) * out.width * info.output_scanline;
    jpeg_read_scanlines(&info, &row, 1);
  }
  jpeg_finish_decompress(&info);
  jpeg_destroy_decompress(&info);
  return "";
}

std::string decodePng(const std::uint8_t* data, std::size_t size, RgbImage& out) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&image, data, size))
    return std::string("PNG: ") + image.message;
  if (image.width == 0 || image.height == 0 || image.width > kMaxSide || image.height > kMaxSide) {
    png_image_free(&image);
    return "PNG: image size out of range";
  }
  image.format = PNG_FORMAT_RGB;
  out.width = static_cast<int>(image.width);
  out.height = static_cast<int>(image.height);
  out.pixels.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, out.pixels.data(), 0, nullptr)) {
    const std::string message = image.message;
    png_image_free(&image);
    return "PNG: " + message;
  }
  return "";
}

}  // namespace

std::string decodeImage(const ImageMsg& m, RgbImage& out) {
  const std::string encoding = m.encoding != nullptr ? m.encoding : "";
  const Encoding* e = nullptr;
  for (const Encoding& candidate : kEncodings)
    if (encoding == candidate.name) e = &candidate;
  if (e == nullptr)
    return fmt::format("encoding '{}' is not read (expected rgb8, bgr8, rgba8, bgra8 or mono8)",
                       encoding);
  if (m.width == 0 || m.height == 0 || m.width > kMaxSide || m.height > kMaxSide)
    return fmt::format("size {}x{} out of range (1..{} a side)", m.width, m.height, kMaxSide);
  const std::size_t row = static_cast<std::size_t>(m.width) * e->channels;
  if (m.step < row)
    return fmt::format("step {} is shorter than a row of {} {} pixels ({} bytes)", m.step, m.width,
                       encoding, row);
  if (m.data._buffer == nullptr ||
      m.data._length < static_cast<std::size_t>(m.step) * (m.height - 1) + row)
    return fmt::format("{} bytes of data for {} rows of step {}", m.data._length, m.height, m.step);
  out.width = static_cast<int>(m.width);
  out.height = static_cast<int>(m.height);
  out.pixels.resize(static_cast<std::size_t>(3) * out.width * out.height);
  std::uint8_t* to = out.pixels.data();
  for (std::uint32_t y = 0; y < m.height; ++y) {
    const std::uint8_t* from = m.data._buffer + static_cast<std::size_t>(m.step) * y;
    for (std::uint32_t x = 0; x < m.width; ++x, from += e->channels, to += 3) {
      to[0] = from[e->r];
      to[1] = from[e->g];
      to[2] = from[e->b];
    }
  }
  return "";
}

std::string decodeCompressedImage(const CompressedImageMsg& m, RgbImage& out) {
  const std::uint8_t* data = m.data._buffer;
  const std::size_t size = data != nullptr ? m.data._length : 0;
  static const std::uint8_t kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (size >= 3 && data[0] == 0xff && data[1] == 0xd8 && data[2] == 0xff)
    return decodeJpeg(data, size, out);
  if (size >= 8 && std::memcmp(data, kPng, 8) == 0) return decodePng(data, size, out);
  return fmt::format("format '{}': the data is neither a JPEG nor a PNG ({} bytes)",
                     m.format != nullptr ? m.format : "", size);
}

void resizeRgb(const RgbImage& in, int width, int height, std::uint8_t* out) {
  if (in.width == width && in.height == height) {
    std::memcpy(out, in.pixels.data(), in.pixels.size());
    return;
  }
  const double sx = static_cast<double>(in.width) / width;
  const double sy = static_cast<double>(in.height) / height;
  for (int y = 0; y < height; ++y) {
    const double fy = std::clamp((y + 0.5) * sy - 0.5, 0.0, in.height - 1.0);
    const int y0 = static_cast<int>(fy);
    const int y1 = std::min(y0 + 1, in.height - 1);
    const double wy = fy - y0;
    for (int x = 0; x < width; ++x) {
      const double fx = std::clamp((x + 0.5) * sx - 0.5, 0.0, in.width - 1.0);
      const int x0 = static_cast<int>(fx);
      const int x1 = std::min(x0 + 1, in.width - 1);
      const double wx = fx - x0;
      const auto at = [&](int xx, int yy, int c) {
        return static_cast<double>(
            in.pixels[(static_cast<std::size_t>(yy) * in.width + xx) * 3 + c]);
      };
      for (int c = 0; c < 3; ++c) {
        const double top = at(x0, y0, c) * (1 - wx) + at(x1, y0, c) * wx;
        const double bottom = at(x0, y1, c) * (1 - wx) + at(x1, y1, c) * wx;
        out[(static_cast<std::size_t>(y) * width + x) * 3 + c] =
            static_cast<std::uint8_t>(std::lround(top * (1 - wy) + bottom * wy));
      }
    }
  }
}

}  // namespace crisp::dds
