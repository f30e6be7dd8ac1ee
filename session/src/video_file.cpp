#include "crisp/session/video_file.hpp"

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/error.h>
#include <libavutil/opt.h>
#include <libswscale/swscale.h>
}

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace crisp::session {
namespace {

std::string ffmpegError(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {};
  av_strerror(code, text, sizeof text);
  return text;
}

}  // namespace

struct VideoFile::Impl {
  ~Impl() {
    sws_freeContext(scaler);
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&codec);
    if (format != nullptr) {
      if (format->pb != nullptr) avio_closep(&format->pb);
      avformat_free_context(format);
    }
  }

  // Sends `input` (nullptr: flush) and writes what the encoder gives back.
  bool encode(const AVFrame* input) noexcept {
    int code = avcodec_send_frame(codec, input);
    if (code < 0) return fail("encoding a frame", code);
    while (true) {
      code = avcodec_receive_packet(codec, packet);
      if (code == AVERROR(EAGAIN) || code == AVERROR_EOF) return true;
      if (code < 0) return fail("encoding a frame", code);
      av_packet_rescale_ts(packet, codec->time_base, stream->time_base);
      packet->stream_index = stream->index;
      code = av_interleaved_write_frame(format, packet);  // takes the packet's data
      if (code < 0) return fail("writing a frame", code);
    }
  }

  bool fail(const char* step, int code) noexcept {
    if (error.empty()) error = "--video " + path + ": " + step + ": " + ffmpegError(code);
    return false;
  }

  std::string path;
  int width = 0, height = 0;
  double fps = 0.0;
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  SwsContext* scaler = nullptr;
  std::uint64_t frames = 0;
  std::int64_t next_pts = 0;
  bool finished = false;
  std::string error;
};

VideoFile::VideoFile(const std::string& path, int width, int height, double fps)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.path = path;
  s.width = width;
  s.height = height;
  s.fps = fps;
  const std::string where = "--video " + path + ": ";
  if (width <= 0 || height <= 0 || width % 2 != 0 || height % 2 != 0)
    throw std::runtime_error(where + "H.264 (yuv420p) needs even image sides, got " +
                             std::to_string(width) + "x" + std::to_string(height));
  if (!(fps > 0.0 && std::isfinite(fps)))
    throw std::runtime_error(where + "the frame rate must be positive");
  av_log_set_level(AV_LOG_ERROR);  // x264's banner and statistics are not the user's business
  int code = avformat_alloc_output_context2(&s.format, nullptr, "mp4", path.c_str());
  if (code < 0 || s.format == nullptr)
    throw std::runtime_error(where + "no MP4 muxer in this FFmpeg (" + ffmpegError(code) + ")");
  const AVCodec* encoder = avcodec_find_encoder_by_name("libx264");
  if (encoder == nullptr) encoder = avcodec_find_encoder(AV_CODEC_ID_H264);
  if (encoder == nullptr)
    throw std::runtime_error(where +
                             "this FFmpeg has no H.264 encoder (Debian's libavcodec "
                             "has libx264)");
  s.stream = avformat_new_stream(s.format, nullptr);
  s.codec = avcodec_alloc_context3(encoder);
  if (s.stream == nullptr || s.codec == nullptr)
    throw std::runtime_error(where + "cannot allocate the encoder");
  const AVRational rate = av_d2q(fps, 100000);
  s.codec->width = width;
  s.codec->height = height;
  s.codec->pix_fmt = AV_PIX_FMT_YUV420P;
  s.codec->time_base = av_inv_q(rate);
  s.codec->framerate = rate;
  s.codec->gop_size = std::max(1, static_cast<int>(std::lround(2.0 * fps)));  // a seek point / 2 s
  // One encoding thread: the machine's other core belongs to the control loop.
  s.codec->thread_count = 1;
  if ((s.format->oformat->flags & AVFMT_GLOBALHEADER) != 0)
    s.codec->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  AVDictionary* options = nullptr;
  av_dict_set(&options, "preset", "veryfast", 0);
  av_dict_set(&options, "crf", "23", 0);
  code = avcodec_open2(s.codec, encoder, &options);
  av_dict_free(&options);
  if (code < 0)
    throw std::runtime_error(where + "cannot open the H.264 encoder (" + ffmpegError(code) + ")");
  code = avcodec_parameters_from_context(s.stream->codecpar, s.codec);
  if (code < 0) throw std::runtime_error(where + "encoder parameters: " + ffmpegError(code));
  s.stream->time_base = s.codec->time_base;
  s.stream->avg_frame_rate = rate;
  code = avio_open(&s.format->pb, path.c_str(), AVIO_FLAG_WRITE);
  if (code < 0)
    throw std::runtime_error(where + "cannot write the file (" + ffmpegError(code) + ")");
  // The index first, so a player or a browser starts before it has read the whole file.
  AVDictionary* muxer = nullptr;
  av_dict_set(&muxer, "movflags", "+faststart", 0);
  code = avformat_write_header(s.format, &muxer);
  av_dict_free(&muxer);
  if (code < 0)
    throw std::runtime_error(where + "cannot write the header (" + ffmpegError(code) + ")");
  s.frame = av_frame_alloc();
  s.packet = av_packet_alloc();
  if (s.frame == nullptr || s.packet == nullptr)
    throw std::runtime_error(where + "cannot allocate a frame");
  s.frame->format = AV_PIX_FMT_YUV420P;
  s.frame->width = width;
  s.frame->height = height;
  code = av_frame_get_buffer(s.frame, 0);
  if (code < 0) throw std::runtime_error(where + "frame buffer: " + ffmpegError(code));
  s.scaler = sws_getContext(width, height, AV_PIX_FMT_RGB24, width, height, AV_PIX_FMT_YUV420P,
                            SWS_BILINEAR, nullptr, nullptr, nullptr);
  if (s.scaler == nullptr) throw std::runtime_error(where + "no RGB to yuv420p conversion");
}

VideoFile::~VideoFile() { finish(); }

bool VideoFile::write(const std::uint8_t* rgb, std::int64_t pts) noexcept {
  Impl& s = *impl_;
  if (s.finished || !s.error.empty()) return false;
  const int code = av_frame_make_writable(s.frame);  // the encoder may still hold the last one
  if (code < 0) return s.fail("frame buffer", code);
  const std::uint8_t* source[1] = {rgb};
  const int stride[1] = {3 * s.width};
  sws_scale(s.scaler, source, stride, 0, s.height, s.frame->data, s.frame->linesize);
  s.frame->pts = std::max(pts, s.next_pts);
  if (!s.encode(s.frame)) return false;
  s.next_pts = s.frame->pts + 1;
  ++s.frames;
  return true;
}

bool VideoFile::finish() noexcept {
  Impl& s = *impl_;
  if (s.finished) return s.error.empty();
  s.finished = true;
  s.encode(nullptr);
  const int code = av_write_trailer(s.format);
  if (code < 0) s.fail("writing the trailer", code);
  const int closed = avio_closep(&s.format->pb);
  if (closed < 0) s.fail("closing the file", closed);
  return s.error.empty();
}

const std::string& VideoFile::path() const noexcept { return impl_->path; }
int VideoFile::width() const noexcept { return impl_->width; }
int VideoFile::height() const noexcept { return impl_->height; }
double VideoFile::fps() const noexcept { return impl_->fps; }
std::uint64_t VideoFile::frames() const noexcept { return impl_->frames; }
std::int64_t VideoFile::nextPts() const noexcept { return impl_->next_pts; }
const std::string& VideoFile::error() const noexcept { return impl_->error; }

}  // namespace crisp::session
