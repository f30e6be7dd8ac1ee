#pragma once
// An HDF5 file of episodes in the robomimic layout, through the HDF5 C API:
//
//   /data                      attrs: total (samples in all demos), env_args (JSON string:
//                              env_name, type "crisp", env_kwargs with robot, preset, backend,
//                              rate_hz, fps, controller parameters, and the action's meaning)
//   /data/demo_N               attrs: num_samples, samples_expected, start_tick, fps
//   /data/demo_N/obs/joint_positions       (N, dof)  rad
//   /data/demo_N/obs/joint_velocities      (N, dof)  rad/s
//   /data/demo_N/obs/joint_torques         (N, dof)  measured joint torque, Nm
//   /data/demo_N/obs/joint_torques_commanded (N, dof) written to the arm, Nm
//   /data/demo_N/obs/ee_pos, ee_quat       (N, 3), (N, 4 x y z w)  end effector, base frame
//   /data/demo_N/obs/target_pos, target_quat (N, 3), (N, 4)  the target being tracked
//   /data/demo_N/obs/external_wrench       (N, 6)  fx fy fz tx ty tz at the end effector
//   with a gripper (EpisodeLayout::gripper):
//   /data/demo_N/obs/gripper_opening       (N, 1)  m between the fingers
//   /data/demo_N/obs/gripper_force         (N, 1)  N, the grasp force applied (+ closing)
//   /data/demo_N/obs/gripper_grasp         (N, 1)  uint8 verdict: 0 none, 1 moving,
//                                          2 reached, 3 held, 4 lost (attribute "states")
//   in simulation, with an object in the scene (EpisodeLayout::object):
//   /data/demo_N/obs/object_pose           (N, 7)  x y z qx qy qz qw, base frame
//   with cameras (EpisodeLayout::images, e.g. --camera wrist):
//   /data/demo_N/obs/<camera>_image        (N, H, W, 3) uint8 RGB, rows from the top, chunked
//                                          one frame a chunk, deflate (HDF5's gzip filter)
//                                          attribute "source": "simulator" or the DDS topic
//   /data/demo_N/image_timestamps/<camera> (N,) float64 loop time of the state each frame
//                                          shows (s; a simulated camera's: the sample's; a
//                                          wire camera's: its message stamp on the loop's clock,
//                                          NaN for a sample before its first frame)
//   with a wire camera (ImageStream::marks_stale, crisp record --wire-camera):
//   /data/demo_N/obs/<camera>_image_stale  (N,) uint8 1 where the sample's frame was older than
//                                          max_image_delay_s (or there was none); the image
//                                          dataset's attributes stale_samples (their count)
//                                          and max_image_delay_s
//   with the control stream (EpisodeLayout::control, every loop tick between the first and the
//   last sample: M = ticks[N-1] - ticks[0] + 1 rows less any lost):
//   /data/demo_N/control/<column> (M,)  one dataset per column of the log CSV, the CSV's names
//                              (crisp/log/log_schema.hpp: t, q1..qn, ..., tick, compute_us);
//                              tick uint64, flags uint32, the rest float64; chunked, deflate.
//                              attrs: columns (the names in the CSV's order, comma-separated),
//                              rows_lost. Sample k is the row whose tick equals ticks[k].
//   /data/demo_N/actions       (N, 7) the commanded target pose x y z qx qy qz qw (absolute,
//                              base frame): what the controller tracked at that sample;
//                              (N, 8) with a gripper: its commanded target, normalized (0
//                              closed, 1 open), as the last column
//   /data/demo_N/rewards, dones (N,) float64 zeros, uint8 (1 at the last sample)
//   /data/demo_N/timestamps    (N,) float64 loop time of each sample (s)
//   /data/demo_N/ticks         (N,) uint64 loop tick of each sample
//
// Every dataset is float64 unless said. Demos are numbered from 0 in the order saved; a
// discarded episode never reaches the file. The file is flushed after each demo, so the
// demos saved so far survive a crash.
#include <cstdint>
#include <string>
#include <vector>

#include "crisp/loop/tick_record.hpp"
#include "crisp/record/frame_source.hpp"

namespace crisp::record {

// What a file's demos hold beyond the arm.
struct EpisodeLayout {
  int dof = 7;
  bool gripper = false;
  double gripper_opening_min = 0.0;  // m: normalizes the gripper's action column
  double gripper_opening_max = 0.08;
  bool object = false;
  std::vector<ImageStream> images;  // obs/<name>_image, one frame per sample
  bool control = false;             // control/<column>: the loop's every tick
};

// The observation keys under obs/, in file order (the arm's alone, or for a layout).
const std::vector<std::string>& observationKeys();
std::vector<std::string> observationKeys(const EpisodeLayout& layout);
// The action's columns: x y z qx qy qz qw [gripper].
std::vector<std::string> actionColumns(const EpisodeLayout& layout);

class EpisodeFile {
 public:
  // Creates the file (it must not exist); throws std::runtime_error naming it.
  EpisodeFile(const std::string& path, const std::string& env_args_json, int dof);
  EpisodeFile(const std::string& path, const std::string& env_args_json,
              const EpisodeLayout& layout);
  ~EpisodeFile();
  EpisodeFile(const EpisodeFile&) = delete;
  EpisodeFile& operator=(const EpisodeFile&) = delete;

  // Writes the next demo_N and flushes; returns its name. Throws std::runtime_error naming
  // the file and the demo when HDF5 refuses (the demo number is not reused).
  // With images: one buffer per layout image stream, its frames one after another (one per
  // sample, height x width x 3 bytes each); per stream, each frame's time (FrameInfo::t;
  // missing: the samples' times) and stale mark (missing: none stale). With the control
  // stream: its rows, in tick order, and how many of the span's ticks are missing.
  std::string writeDemo(const std::vector<loop::TickRecord>& samples,
                        std::uint64_t samples_expected, double fps,
                        const std::vector<std::vector<std::uint8_t>>& images = {},
                        const std::vector<std::vector<double>>& image_times = {},
                        const std::vector<std::vector<std::uint8_t>>& image_stale = {},
                        const std::vector<loop::TickRecord>& control = {},
                        std::uint64_t control_lost = 0);
  void close();  // throws like writeDemo
  const std::string& path() const noexcept { return path_; }
  int demos() const noexcept { return demos_; }
  std::string nextDemoName() const { return "demo_" + std::to_string(next_demo_); }
  std::uint64_t total() const noexcept { return total_; }

 private:
  std::string path_;
  EpisodeLayout layout_;
  std::int64_t file_ = -1;  // hid_t
  std::int64_t data_ = -1;
  int demos_ = 0;
  int next_demo_ = 0;
  std::uint64_t total_ = 0;
};

}  // namespace crisp::record
