// The parts of cameras on the wire that need no network: a driver's images decoded to RGB
// (each 8-bit encoding, a padded row step, JPEG and PNG made here by libjpeg and libpng),
// refused with a reason, resized; a pinhole's intrinsics from fovy; and the loop's grid kept
// across skipped deadlines (TickGrid), which pairs samples with frames' stamps.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
// clang-format off: jpeglib.h needs stdio.h first
#include <jpeglib.h>
#include <cstdio>
// clang-format on
#include <png.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "crisp/dds/camera_wire.hpp"
#include "crisp/dds/image_decoding.hpp"
#include "crisp/dds/tick_grid.hpp"

namespace crisp::dds {
namespace {

using ::testing::HasSubstr;

// A 5x3 RGB test card: red from x, green from y, blue constant.
std::vector<std::uint8_t> card(int width = 5, int height = 3) {
  std::vector<std::uint8_t> rgb;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      rgb.insert(rgb.end(),
                 {static_cast<std::uint8_t>(40 * x), static_cast<std::uint8_t>(70 * y), 200});
  return rgb;
}

// An Image message over `bytes` (kept alive by the caller).
ImageMsg imageMessage(const char* encoding, int width, int height, int step,
                      std::vector<std::uint8_t>& bytes) {
  ImageMsg m{};
  m.encoding = const_cast<char*>(encoding);
  m.width = static_cast<std::uint32_t>(width);
  m.height = static_cast<std::uint32_t>(height);
  m.step = static_cast<std::uint32_t>(step);
  m.data._buffer = bytes.data();
  m.data._length = m.data._maximum = static_cast<std::uint32_t>(bytes.size());
  return m;
}

// The card in a driver's layout: channels in the order given (by letter of "rgba"), rows
// padded to `step` bytes.
std::vector<std::uint8_t> layout(const std::string& order, int step, int width = 5,
                                 int height = 3) {
  const std::vector<std::uint8_t> rgb = card(width, height);
  std::vector<std::uint8_t> out(static_cast<std::size_t>(step) * height, 0xee);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      for (std::size_t c = 0; c < order.size(); ++c) {
        const std::size_t from = (static_cast<std::size_t>(y) * width + x) * 3;
        const char which = order[c];
        const std::uint8_t v = which == 'r'   ? rgb[from]
                               : which == 'g' ? rgb[from + 1]
                               : which == 'b' ? rgb[from + 2]
                               : which == 'a' ? 255
                                              : rgb[from];  // mono: the red channel
        out[static_cast<std::size_t>(y) * step + x * order.size() + c] = v;
      }
  return out;
}

TEST(CameraWire, EachEncodingDecodesToTheSameRgbWhateverTheRowStep) {
  const std::vector<std::uint8_t> expected = card();
  struct Case {
    const char* encoding;
    std::string order;
  };
  for (const Case& c :
       {Case{"rgb8", "rgb"}, Case{"bgr8", "bgr"}, Case{"rgba8", "rgba"}, Case{"bgra8", "bgra"}}) {
    SCOPED_TRACE(c.encoding);
    for (int pad : {0, 3}) {
      const int step = 5 * static_cast<int>(c.order.size()) + pad;
      std::vector<std::uint8_t> bytes = layout(c.order, step);
      RgbImage out;
      EXPECT_EQ(decodeImage(imageMessage(c.encoding, 5, 3, step, bytes), out), "");
      EXPECT_EQ(out.width, 5);
      EXPECT_EQ(out.height, 3);
      EXPECT_EQ(out.pixels, expected);
    }
  }
  // mono8: grey, every channel the one value.
  std::vector<std::uint8_t> bytes = layout("m", 5);
  RgbImage grey;
  ASSERT_EQ(decodeImage(imageMessage("mono8", 5, 3, 5, bytes), grey), "");
  for (std::size_t i = 0; i < grey.pixels.size(); ++i)
    EXPECT_EQ(grey.pixels[i], expected[i / 3 * 3]) << i;
}

TEST(CameraWire, BadImagesAreRefusedWithTheirFault) {
  std::vector<std::uint8_t> bytes = layout("rgb", 15);
  RgbImage out;
  EXPECT_THAT(decodeImage(imageMessage("16UC1", 5, 3, 15, bytes), out),
              HasSubstr("encoding '16UC1' is not read (expected rgb8, bgr8"));
  EXPECT_THAT(decodeImage(imageMessage("rgb8", 5, 3, 14, bytes), out),
              HasSubstr("step 14 is shorter than a row of 5 rgb8 pixels (15 bytes)"));
  EXPECT_THAT(decodeImage(imageMessage("rgb8", 5, 4, 15, bytes), out),
              HasSubstr("45 bytes of data for 4 rows of step 15"));
  EXPECT_THAT(decodeImage(imageMessage("rgb8", 0, 3, 15, bytes), out),
              HasSubstr("size 0x3 out of range"));
  CompressedImageMsg garbage{};
  char format[] = "jpeg";
  garbage.format = format;
  garbage.data._buffer = bytes.data();
  garbage.data._length = static_cast<std::uint32_t>(bytes.size());
  EXPECT_THAT(decodeCompressedImage(garbage, out),
              HasSubstr("format 'jpeg': the data is neither a JPEG nor a PNG (45 bytes)"));
  // A JPEG cut short: libjpeg's own words, no crash.
  std::vector<std::uint8_t> cut = {0xff, 0xd8, 0xff, 0xe0, 0x00, 0x10};
  garbage.data._buffer = cut.data();
  garbage.data._length = static_cast<std::uint32_t>(cut.size());
  EXPECT_THAT(decodeCompressedImage(garbage, out), HasSubstr("JPEG: "));
}

std::vector<std::uint8_t> encodePng(int width, int height, const std::vector<std::uint8_t>& rgb) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = static_cast<png_uint_32>(width);
  image.height = static_cast<png_uint_32>(height);
  image.format = PNG_FORMAT_RGB;
  png_alloc_size_t size = 0;
  EXPECT_TRUE(png_image_write_to_memory(&image, nullptr, &size, 0, rgb.data(), 0, nullptr));
  std::vector<std::uint8_t> png(size);
  EXPECT_TRUE(png_image_write_to_memory(&image, png.data(), &size, 0, rgb.data(), 0, nullptr));
  png.resize(size);
  return png;
}

std::vector<std::uint8_t> encodeJpeg(int width, int height, const std::vector<std::uint8_t>& rgb) {
  jpeg_compress_struct info{};
  jpeg_error_mgr error{};
  info.err = jpeg_std_error(&error);
  jpeg_create_compress(&info);
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  jpeg_mem_dest(&info, &buffer, &size);
  info.image_width = static_cast<JDIMENSION>(width);
  info.image_height = static_cast<JDIMENSION>(height);
  info.input_components = 3;
  info.in_color_space = JCS_RGB;
  jpeg_set_defaults(&info);
  jpeg_set_quality(&info, 95, TRUE);
  jpeg_start_compress(&info, TRUE);
  while (info.next_scanline < info.image_height) {
    JSAMPROW row = const_cast<std::uint8_t*>(rgb.data()) +
                   static_cast<std::size_t>(3) * width * info.next_scanline;
    jpeg_write_scanlines(&info, &row, 1);
  }
  jpeg_finish_compress(&info);
  std::vector<std::uint8_t> jpeg(buffer, buffer + size);
  jpeg_destroy_compress(&info);
  free(buffer);
  return jpeg;
}

TEST(CameraWire, CompressedImagesDecodeByTheirSignaturePngExactlyJpegClosely) {
  // A smooth 64x48 picture (JPEG's blocks keep smooth content within a few levels).
  const int w = 64, h = 48;
  std::vector<std::uint8_t> rgb;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      rgb.insert(rgb.end(), {static_cast<std::uint8_t>(3 * x), static_cast<std::uint8_t>(4 * y),
                             static_cast<std::uint8_t>(100 + x + y)});
  char format[] = "rgb8; compressed bgr8";  // image_transport's words: not what decides
  for (const bool png : {true, false}) {
    SCOPED_TRACE(png ? "png" : "jpeg");
    std::vector<std::uint8_t> data = png ? encodePng(w, h, rgb) : encodeJpeg(w, h, rgb);
    CompressedImageMsg m{};
    m.format = format;
    m.data._buffer = data.data();
    m.data._length = m.data._maximum = static_cast<std::uint32_t>(data.size());
    RgbImage out;
    ASSERT_EQ(decodeCompressedImage(m, out), "");
    ASSERT_EQ(out.width, w);
    ASSERT_EQ(out.height, h);
    ASSERT_EQ(out.pixels.size(), rgb.size());
    int worst = 0;
    for (std::size_t i = 0; i < rgb.size(); ++i)
      worst = std::max(worst, std::abs(int(out.pixels[i]) - int(rgb[i])));
    EXPECT_LE(worst, png ? 0 : 8);
  }
}

TEST(CameraWire, ResizeCopiesAtTheSameSizeAndSamplesBilinearlyOtherwise) {
  RgbImage in{5, 3, card()};
  std::vector<std::uint8_t> same(in.pixels.size());
  resizeRgb(in, 5, 3, same.data());
  EXPECT_EQ(same, in.pixels);
  // 2x1 -> 1x1: the mean of the two pixels; a constant image stays constant at any size.
  RgbImage pair{2, 1, {0, 100, 200, 100, 200, 0}};
  std::uint8_t one[3];
  resizeRgb(pair, 1, 1, one);
  EXPECT_EQ(one[0], 50);
  EXPECT_EQ(one[1], 150);
  EXPECT_EQ(one[2], 100);
  RgbImage flat{3, 2, std::vector<std::uint8_t>(18, 77)};
  std::vector<std::uint8_t> big(3 * 7 * 5);
  resizeRgb(flat, 7, 5, big.data());
  for (std::uint8_t v : big) EXPECT_EQ(v, 77);
}

TEST(CameraWire, PinholeIntrinsicsFromFovyAndSize) {
  // fovy 90: the image's half-height is the focal length.
  const CameraIntrinsics k = pinholeIntrinsics(640, 480, 90.0);
  EXPECT_NEAR(k.fy, 240.0, 1e-9);
  EXPECT_NEAR(k.fx, 240.0, 1e-9);
  EXPECT_DOUBLE_EQ(k.cx, 320.0);
  EXPECT_DOUBLE_EQ(k.cy, 240.0);
  const CameraIntrinsics wrist = pinholeIntrinsics(224, 224, 60.0);
  EXPECT_NEAR(wrist.fy, 112.0 / std::tan(M_PI / 6), 1e-9);
  EXPECT_EQ(cameraImageTopic("wrist"), "camera/wrist/color/image_rect_raw");
  EXPECT_EQ(cameraInfoTopic("wrist"), "camera/wrist/color/camera_info");
  EXPECT_EQ(cameraCompressedTopic("camera/wrist/color/image_rect_raw"),
            "camera/wrist/color/image_rect_raw/compressed");
}

TEST(CameraWire, TheGridKeepsEachStretchBetweenSkippedDeadlines) {
  constexpr std::int64_t ms = 1'000'000;
  const std::int64_t origin = 5'000 * ms;
  TickGrid grid(0.001);
  EXPECT_FALSE(grid.calibrated());
  // Ticks 0..99 on time (observed 0.2 ms after their deadline, 0.1 ms of it accounted for).
  for (std::uint64_t tick = 0; tick < 100; ++tick)
    grid.observe(tick, 50.0, 50.0, origin + static_cast<std::int64_t>(tick) * ms + ms / 5);
  ASSERT_TRUE(grid.calibrated());
  EXPECT_NEAR(grid.deadline(50), origin + 50 * ms, ms / 5 + 1);
  // Then the loop stalls 30 ms: tick 100 is due 30 ms late on a moved grid.
  const std::int64_t moved = origin + 30 * ms;
  for (std::uint64_t tick = 100; tick < 200; ++tick)
    grid.observe(tick, 50.0, 50.0, moved + static_cast<std::int64_t>(tick) * ms + ms / 10);
  // A tick from before the stall keeps its own deadline; one after it the moved grid's.
  EXPECT_NEAR(grid.deadline(50), origin + 50 * ms, ms / 5 + 1);
  EXPECT_NEAR(grid.deadline(150), moved + 150 * ms, ms / 10 + 1);
  // Instants: loop time on their stretch's grid; the stalled 30 ms map to tick 100's time.
  EXPECT_NEAR(grid.loopTime(origin + 42 * ms), 0.042, 3e-4);
  EXPECT_NEAR(grid.loopTime(origin + 115 * ms), 0.100, 1e-9);
  EXPECT_NEAR(grid.loopTime(moved + 150 * ms), 0.150, 2e-4);
  // Never back in time across the stall.
  double last = -1.0;
  for (std::int64_t t = origin; t < moved + 200 * ms; t += ms / 2) {
    const double loop_time = grid.loopTime(t);
    EXPECT_GE(loop_time, last);
    last = loop_time;
  }
}

}  // namespace
}  // namespace crisp::dds
