#pragma once
// --video FILE.mp4 [--video-camera NAME[:WIDTHxHEIGHT]] on crisp run, teleop, record and bench
// grasp (crisp-run(1), VIDEO): one of the simulator's cameras rendered at its fps into an H.264
// MP4. The loop hands the frames' ticks over its frame ring (LoopConfig::frame_fps); a thread of
// its own renders each from its tick record (sim::CameraRenderer, so frame k shows tick k) and
// encodes it (VideoFile). The loop never waits for it in real time: a frame the ring cannot
// take is counted as dropped (a free-running loop, with no deadline, waits instead).
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "crisp/loop/control_loop.hpp"
#include "crisp/session/camera_description.hpp"
#include "crisp/session/video_file.hpp"
#include "crisp/sim/mujoco_plant.hpp"

namespace crisp::session {

struct VideoChoice {
  std::string path;    // --video FILE.mp4
  std::string camera;  // --video-camera NAME[:WIDTHxHEIGHT]; empty: the robot's first camera
  // A file an earlier session began, continued after its last frame (crisp bench grasp: every
  // trial in one file); null: the session creates `path`.
  std::shared_ptr<VideoFile> file;
};

// Frames the loop may hand over ahead of the renderer: about two seconds at 30 fps.
inline constexpr std::size_t kVideoFrameCapacity = 64;

// The camera a choice renders, from the robot's (`robot` names it in errors). Throws SpecError
// naming --video (not a .mp4 path, a robot without cameras) or --video-camera (no such camera,
// a bad or odd size).
CameraDescription videoCamera(const VideoChoice& choice,
                              const std::vector<CameraDescription>& robot_cameras,
                              const std::string& robot);

// Before the loop is made: its frame ring at the camera's fps.
void configureVideo(const CameraDescription& camera, loop::LoopConfig& config);

class VideoRecording {
 public:
  // Opens the file (std::runtime_error naming --video and the path when it cannot be written)
  // and the renderer; SpecError when there is no simulator to render (backend names it). The
  // loop must have been configured by configureVideo.
  static std::unique_ptr<VideoRecording> open(const VideoChoice& choice,
                                              const CameraDescription& camera,
                                              loop::ControlLoop& loop,
                                              const sim::MujocoPlant* plant,
                                              const std::string& backend);
  ~VideoRecording();
  VideoRecording(const VideoRecording&) = delete;
  VideoRecording& operator=(const VideoRecording&) = delete;

  void start();  // the rendering and encoding thread
  // After the loop has stopped: the rest of the frames, the file finished (unless another
  // session continues it) and the summary's "video": path, camera, width, height, fps, frames
  // (this session's), dropped, failed, error.
  nlohmann::json finish();
  // After finish(): frames were lost to rendering or the file could not be written.
  bool failed() const noexcept;

 private:
  struct Parts;
  explicit VideoRecording(std::unique_ptr<Parts> parts);
  void run() noexcept;
  std::unique_ptr<Parts> parts_;
};

}  // namespace crisp::session
