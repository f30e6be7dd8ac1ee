#pragma once
// Frames stored at the size a policy wants (--image-size): another frame source's images,
// each resampled by area averaging (every stored pixel the mean of the source pixels it covers,
// partly covered ones by their share), as OpenCV's INTER_AREA shrinks. On the recorder thread,
// after the capture; the buffers and weights are made here, so a capture allocates nothing.
#include <cstdint>
#include <vector>

#include "crisp/record/frame_source.hpp"

namespace crisp::record {

// The weights of one axis: stored index o takes source indices taps[begin[o]..begin[o+1]).
struct AreaTaps {
  std::vector<std::size_t> begin;
  std::vector<int> index;
  std::vector<float> weight;  // sums to 1 for each stored index
};
AreaTaps areaTaps(int source_size, int stored_size);

// Resamples one RGB image (rows from the top): source height x width x 3 bytes into stored
// rows x columns x 3; scratch holds source height x stored width x 3 floats.
void resampleArea(const std::uint8_t* source, int source_width, const AreaTaps& columns,
                  const AreaTaps& rows, std::vector<float>& scratch, std::uint8_t* stored);

class ResizedFrames : public FrameSource {
 public:
  // source must outlive this; every stream of it is stored at width x height.
  ResizedFrames(FrameSource& source, int width, int height);

  const std::vector<ImageStream>& streams() const override { return streams_; }
  bool capture(const loop::TickRecord& sample, std::uint8_t* const* images,
               FrameInfo* frames) noexcept override;
  void pass(const loop::TickRecord& sample) noexcept override { source_.pass(sample); }
  void release() noexcept override { source_.release(); }

 private:
  FrameSource& source_;
  std::vector<ImageStream> streams_;
  std::vector<std::vector<std::uint8_t>> rendered_;  // per stream, at the source's size
  std::vector<std::uint8_t*> rendered_pointers_;
  std::vector<AreaTaps> columns_, rows_;
  std::vector<float> scratch_;
};

}  // namespace crisp::record
