// Frames stored at the policy's size (record::ResizedFrames, --image-size): each stored pixel the
// area-weighted mean of the source pixels it covers, flat images stay flat, shapes as asked, and
// a capture allocates nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "allocation_counter.hpp"
#include "crisp/record/resized_frames.hpp"

namespace crisp::record {
namespace {

// One stream whose pixel (x, y) is (x + tick, y, x + y) (mod 256).
class PatternFrames : public FrameSource {
 public:
  PatternFrames(int width, int height) : streams_{{"pattern", width, height}} {}
  const std::vector<ImageStream>& streams() const override { return streams_; }
  bool capture(const loop::TickRecord& sample, std::uint8_t* const* images,
               FrameInfo* frames) noexcept override {
    frames[0] = {sample.t, false};
    const ImageStream& s = streams_[0];
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x) {
        std::uint8_t* p = images[0] + (static_cast<std::size_t>(y) * s.width + x) * 3;
        p[0] = static_cast<std::uint8_t>(x + sample.tick);
        p[1] = static_cast<std::uint8_t>(y);
        p[2] = static_cast<std::uint8_t>(x + y);
      }
    return !fail;
  }
  bool fail = false;

 private:
  std::vector<ImageStream> streams_;
};

TEST(ResizedFrames, AnIntegerShrinkIsTheMeanOfEachBlock) {
  PatternFrames source(96, 72);
  ResizedFrames resized(source, 32, 24);
  ASSERT_EQ(resized.streams().size(), 1u);
  EXPECT_EQ(resized.streams()[0].width, 32);
  EXPECT_EQ(resized.streams()[0].height, 24);
  EXPECT_EQ(resized.streams()[0].name, "pattern");
  std::vector<std::uint8_t> stored(resized.streams()[0].bytes());
  std::uint8_t* images[] = {stored.data()};
  loop::TickRecord sample;
  FrameInfo frame;
  ASSERT_TRUE(resized.capture(sample, images, &frame));
  for (int y = 0; y < 24; ++y)
    for (int x = 0; x < 32; ++x) {
      // The 3 x 3 block's mean: red 3x + 1, green 3y + 1, blue 3x + 3y + 2.
      const std::uint8_t* p = stored.data() + (static_cast<std::size_t>(y) * 32 + x) * 3;
      ASSERT_EQ(p[0], 3 * x + 1) << x << "," << y;
      ASSERT_EQ(p[1], 3 * y + 1) << x << "," << y;
      ASSERT_EQ(p[2], 3 * x + 3 * y + 2) << x << "," << y;
    }
}

TEST(ResizedFrames, AFractionalShrinkWeighsPartlyCoveredPixelsByTheirShare) {
  // 5 source columns into 2: stored 0 covers 0, 1 and half of 2; stored 1 the other half, 3, 4.
  const AreaTaps taps = areaTaps(5, 2);
  ASSERT_EQ(taps.begin, (std::vector<std::size_t>{0, 3, 6}));
  EXPECT_EQ(taps.index, (std::vector<int>{0, 1, 2, 2, 3, 4}));
  for (std::size_t t = 0; t < 6; ++t)
    EXPECT_NEAR(taps.weight[t], (t == 2 || t == 3) ? 0.2 : 0.4, 1e-6) << t;
  // A horizontal ramp 0, 50, 100, 150, 200: (0.4 * 0 + 0.4 * 50 + 0.2 * 100) = 40, and 160.
  std::vector<std::uint8_t> ramp;
  for (int x = 0; x < 5; ++x) ramp.insert(ramp.end(), 3, static_cast<std::uint8_t>(50 * x));
  std::vector<float> scratch(1 * 2 * 3);
  std::uint8_t out[6];
  resampleArea(ramp.data(), 5, taps, areaTaps(1, 1), scratch, out);
  EXPECT_EQ(out[0], 40);
  EXPECT_EQ(out[3], 160);
}

TEST(ResizedFrames, FlatImagesStayFlatAndEnlargingRepeatsPixels) {
  for (const auto& [from, to] : {std::pair{640, 224}, std::pair{480, 224}, std::pair{7, 3},
                                 std::pair{3, 7}, std::pair{224, 224}}) {
    const AreaTaps taps = areaTaps(from, to);
    ASSERT_EQ(taps.begin.size(), static_cast<std::size_t>(to) + 1);
    std::vector<std::uint8_t> flat(static_cast<std::size_t>(from) * 3, 201);
    std::vector<float> scratch(static_cast<std::size_t>(to) * 3);
    std::vector<std::uint8_t> out(static_cast<std::size_t>(to) * 3);
    resampleArea(flat.data(), from, taps, areaTaps(1, 1), scratch, out.data());
    for (std::uint8_t v : out) ASSERT_EQ(v, 201) << from << " -> " << to;
  }
  // The same size is the image itself; 2 -> 4 repeats each pixel twice.
  const AreaTaps same = areaTaps(5, 5);
  EXPECT_EQ(same.index, (std::vector<int>{0, 1, 2, 3, 4}));
  const AreaTaps twice = areaTaps(2, 4);
  EXPECT_EQ(twice.index, (std::vector<int>{0, 0, 1, 1}));
}

TEST(ResizedFrames, ACaptureAllocatesNothingAndAFailedOneIsPassedOn) {
  PatternFrames source(640, 480);
  ResizedFrames resized(source, 224, 224);
  std::vector<std::uint8_t> stored(resized.streams()[0].bytes());
  std::uint8_t* images[] = {stored.data()};
  loop::TickRecord sample;
  sample.tick = 5;
  const long before = crisp::test::countedAllocations();
  crisp::test::beginCountingOnThisThread();
  FrameInfo frame;
  const bool captured = resized.capture(sample, images, &frame);
  crisp::test::endCountingOnThisThread();
  EXPECT_TRUE(captured);
  EXPECT_EQ(crisp::test::countedAllocations() - before, 0);
  source.fail = true;
  EXPECT_FALSE(resized.capture(sample, images, &frame));
}

}  // namespace
}  // namespace crisp::record
