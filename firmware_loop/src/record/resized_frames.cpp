#include "crisp/record/resized_frames.hpp"

#include <algorithm>
#include <cmath>

namespace crisp::record {

AreaTaps areaTaps(int source_size, int stored_size) {
  AreaTaps taps;
  const double scale = static_cast<double>(source_size) / stored_size;
  for (int o = 0; o < stored_size; ++o) {
    taps.begin.push_back(taps.index.size());
    // The source interval stored pixel o covers; when enlarging (scale < 1) it lies within one
    // source pixel, which it then takes whole.
    const double from = o * scale, to = (o + 1) * scale;
    const int first = static_cast<int>(std::floor(from));
    const int last = std::min(source_size - 1, static_cast<int>(std::ceil(to)) - 1);
    for (int i = first; i <= std::max(first, last); ++i) {
      const double overlap = std::min<double>(i + 1, to) - std::max<double>(i, from);
      if (overlap <= 0.0 && last > first) continue;
      taps.index.push_back(i);
      taps.weight.push_back(static_cast<float>(std::max(overlap, 1e-12) / (to - from)));
    }
    // Exactly 1 in float, so that a flat image stays flat.
    float sum = 0.0f;
    for (std::size_t t = taps.begin.back(); t < taps.index.size(); ++t) sum += taps.weight[t];
    for (std::size_t t = taps.begin.back(); t < taps.index.size(); ++t) taps.weight[t] /= sum;
  }
  taps.begin.push_back(taps.index.size());
  return taps;
}

void resampleArea(const std::uint8_t* source, int source_width, const AreaTaps& columns,
                  const AreaTaps& rows, std::vector<float>& scratch, std::uint8_t* stored) {
  const std::size_t stored_width = columns.begin.size() - 1;
  const std::size_t stored_height = rows.begin.size() - 1;
  const std::size_t source_height = scratch.size() / (3 * stored_width);
  // Along the rows first, into floats; then down the columns, rounded to bytes.
  for (std::size_t y = 0; y < source_height; ++y) {
    const std::uint8_t* in = source + y * static_cast<std::size_t>(source_width) * 3;
    float* out = scratch.data() + y * stored_width * 3;
    for (std::size_t x = 0; x < stored_width; ++x) {
      float r = 0, g = 0, b = 0;
      for (std::size_t t = columns.begin[x]; t < columns.begin[x + 1]; ++t) {
        const std::uint8_t* p = in + static_cast<std::size_t>(columns.index[t]) * 3;
        const float w = columns.weight[t];
        r += w * p[0];
        g += w * p[1];
        b += w * p[2];
      }
      out[3 * x] = r;
      out[3 * x + 1] = g;
      out[3 * x + 2] = b;
    }
  }
  for (std::size_t y = 0; y < stored_height; ++y) {
    std::uint8_t* out = stored + y * stored_width * 3;
    for (std::size_t c = 0; c < stored_width * 3; ++c) {
      float value = 0;
      for (std::size_t t = rows.begin[y]; t < rows.begin[y + 1]; ++t)
        value += rows.weight[t] *
                 scratch[static_cast<std::size_t>(rows.index[t]) * stored_width * 3 + c];
      out[c] = static_cast<std::uint8_t>(std::clamp(std::lround(value), 0L, 255L));
    }
  }
}

ResizedFrames::ResizedFrames(FrameSource& source, int width, int height) : source_(source) {
  std::size_t scratch = 0;
  for (const ImageStream& s : source.streams()) {
    ImageStream stored = s;  // its name, source and stale marks
    stored.width = width;
    stored.height = height;
    streams_.push_back(stored);
    rendered_.emplace_back(s.bytes());
    columns_.push_back(areaTaps(s.width, width));
    rows_.push_back(areaTaps(s.height, height));
    scratch = std::max(scratch, static_cast<std::size_t>(s.height) * width * 3);
  }
  for (std::vector<std::uint8_t>& r : rendered_) rendered_pointers_.push_back(r.data());
  scratch_.reserve(scratch);
}

bool ResizedFrames::capture(const loop::TickRecord& sample, std::uint8_t* const* images,
                            FrameInfo* frames) noexcept {
  if (!source_.capture(sample, rendered_pointers_.data(), frames)) return false;
  const std::vector<ImageStream>& sources = source_.streams();
  for (std::size_t i = 0; i < streams_.size(); ++i) {
    scratch_.resize(static_cast<std::size_t>(sources[i].height) * streams_[i].width *
                    3);  // reserved
    resampleArea(rendered_[i].data(), sources[i].width, columns_[i], rows_[i], scratch_, images[i]);
  }
  return true;
}

}  // namespace crisp::record
