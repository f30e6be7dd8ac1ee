#pragma once
// Reads a video file back through FFmpeg's libavformat/libavcodec, as a player would: the
// stream's codec, size and frame rate, and every frame decoded to RGB (rows from the top) with
// its time. For tests of --video (link PkgConfig::FFMPEG).
extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/pixdesc.h>
#include <libswscale/swscale.h>
}

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace crisp::test {

struct DecodedVideo {
  std::string codec;   // e.g. "h264"
  std::string format;  // the container's names, e.g. "mov,mp4,m4a,3gp,3g2,mj2"
  std::string pixel_format;
  int width = 0, height = 0;
  double fps = 0.0;                               // the stream's average frame rate
  std::vector<std::vector<std::uint8_t>> frames;  // RGB, height x width x 3
  std::vector<double> times_s;                    // each frame's presentation time
};

inline DecodedVideo decodeVideo(const std::string& path) {
  DecodedVideo video;
  AVFormatContext* format = nullptr;
  if (avformat_open_input(&format, path.c_str(), nullptr, nullptr) < 0)
    throw std::runtime_error("cannot open " + path);
  struct Closer {
    AVFormatContext** format;
    AVCodecContext* codec = nullptr;
    AVFrame* frame = nullptr;
    AVPacket* packet = nullptr;
    SwsContext* scaler = nullptr;
    ~Closer() {
      sws_freeContext(scaler);
      av_packet_free(&packet);
      av_frame_free(&frame);
      avcodec_free_context(&codec);
      avformat_close_input(format);
    }
  } closer{&format};
  if (avformat_find_stream_info(format, nullptr) < 0)
    throw std::runtime_error("no stream information in " + path);
  const AVCodec* decoder = nullptr;
  const int index = av_find_best_stream(format, AVMEDIA_TYPE_VIDEO, -1, -1, &decoder, 0);
  if (index < 0 || decoder == nullptr) throw std::runtime_error("no video stream in " + path);
  const AVStream* stream = format->streams[index];
  video.format = format->iformat->name;
  video.codec = avcodec_get_name(stream->codecpar->codec_id);
  video.width = stream->codecpar->width;
  video.height = stream->codecpar->height;
  video.fps = av_q2d(stream->avg_frame_rate);
  const char* pixel = av_get_pix_fmt_name(static_cast<AVPixelFormat>(stream->codecpar->format));
  video.pixel_format = pixel != nullptr ? pixel : "";
  closer.codec = avcodec_alloc_context3(decoder);
  avcodec_parameters_to_context(closer.codec, stream->codecpar);
  if (avcodec_open2(closer.codec, decoder, nullptr) < 0)
    throw std::runtime_error("cannot open the decoder of " + path);
  closer.frame = av_frame_alloc();
  closer.packet = av_packet_alloc();
  const auto take = [&] {
    while (avcodec_receive_frame(closer.codec, closer.frame) == 0) {
      const AVFrame* f = closer.frame;
      closer.scaler = sws_getCachedContext(
          closer.scaler, f->width, f->height, static_cast<AVPixelFormat>(f->format), f->width,
          f->height, AV_PIX_FMT_RGB24, SWS_BILINEAR, nullptr, nullptr, nullptr);
      std::vector<std::uint8_t> rgb(static_cast<std::size_t>(3) * f->width * f->height);
      std::uint8_t* planes[1] = {rgb.data()};
      const int stride[1] = {3 * f->width};
      sws_scale(closer.scaler, f->data, f->linesize, 0, f->height, planes, stride);
      video.frames.push_back(std::move(rgb));
      video.times_s.push_back(static_cast<double>(f->best_effort_timestamp) *
                              av_q2d(stream->time_base));
    }
  };
  while (av_read_frame(format, closer.packet) >= 0) {
    if (closer.packet->stream_index == index) avcodec_send_packet(closer.codec, closer.packet);
    av_packet_unref(closer.packet);
    take();
  }
  avcodec_send_packet(closer.codec, nullptr);  // the frames the decoder still holds
  take();
  return video;
}

// Mean absolute difference of two RGB frames of the same size, per channel value (0..255).
inline double meanAbsoluteDifference(const std::vector<std::uint8_t>& a,
                                     const std::vector<std::uint8_t>& b) {
  if (a.size() != b.size() || a.empty()) return -1.0;
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += a[i] > b[i] ? a[i] - b[i] : b[i] - a[i];
  return sum / static_cast<double>(a.size());
}

}  // namespace crisp::test
