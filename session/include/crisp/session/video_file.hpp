#pragma once
// An MP4 file of H.264 video (yuv420p, the format every standard player takes), written through
// FFmpeg's libraries (libavcodec with libx264, libavformat, libswscale) from RGB frames. One
// thread writes it; frames carry their place on the timeline (pts, in frames of 1/fps), so a
// frame dropped upstream leaves a gap in time instead of shifting what follows.
#include <cstdint>
#include <memory>
#include <string>

namespace crisp::session {

class VideoFile {
 public:
  // Creates `path` and writes the header. Throws std::runtime_error naming the path (cannot be
  // written, no H.264 encoder in this FFmpeg) or the size (H.264 in yuv420p wants even sides).
  VideoFile(const std::string& path, int width, int height, double fps);
  ~VideoFile();  // finishes the file if finish() was not called (errors then are lost)
  VideoFile(const VideoFile&) = delete;
  VideoFile& operator=(const VideoFile&) = delete;

  // Encodes one frame (height x width x 3 bytes, RGB, rows from the top) at `pts`; a pts not
  // after the previous one is moved just after it. False on an encoder or write error (error()
  // says which); the file is then finished as far as it goes.
  bool write(const std::uint8_t* rgb, std::int64_t pts) noexcept;
  // Flushes the encoder and writes the trailer; idempotent. False on an error.
  bool finish() noexcept;

  const std::string& path() const noexcept;
  int width() const noexcept;
  int height() const noexcept;
  double fps() const noexcept;
  std::uint64_t frames() const noexcept;  // written so far
  std::int64_t nextPts() const noexcept;  // just after the last frame's (0 at first)
  const std::string& error() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace crisp::session
