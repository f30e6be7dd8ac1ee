#pragma once
// Reads back one demo of an episode file that crisp wrote (episode_file.hpp: the robomimic
// layout) as TickRecords, e.g. to replay it (crisp view FILE): the arm's observations, the
// target, the gripper and the object where the file has them, the sample's tick and time; and
// the frames of its cameras, one at a time.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "crisp/loop/tick_record.hpp"
#include "crisp/record/frame_source.hpp"

namespace crisp::record {

// Not an HDF5 file, not crisp's layout, a dataset of the wrong shape or type: the message
// names the file and the dataset (or attribute) and what was expected.
class EpisodeReadError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct EpisodeDemo {
  std::string env_args;            // /data's env_args (JSON text)
  std::vector<std::string> demos;  // every demo of the file, in number order
  std::string demo;                // the one read
  double fps = 0.0;
  int dof = 0;
  bool gripper = false, object = false;
  std::vector<ImageStream> images;        // obs/<name>_image
  std::vector<loop::TickRecord> samples;  // position and rotation errors computed
};

// demo: a name (demo_3) or empty for the first. Throws EpisodeReadError.
EpisodeDemo readEpisodeDemo(const std::string& path, const std::string& demo);

// Frame `index` of camera `stream` of `demo` into rgb (height x width x 3 bytes). Throws
// EpisodeReadError.
void readEpisodeImage(const std::string& path, const std::string& demo, const ImageStream& stream,
                      std::size_t index, std::uint8_t* rgb);

}  // namespace crisp::record
