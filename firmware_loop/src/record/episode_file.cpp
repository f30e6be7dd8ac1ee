#include "crisp/record/episode_file.hpp"

#include <hdf5.h>

#include <algorithm>
#include <functional>
#include <stdexcept>
#include <type_traits>

#include "crisp/log/log_schema.hpp"
#include "crisp/loop/log_values.hpp"
#include "crisp/sanitizer_build.hpp"

// After a failed H5Fclose (a full disk) HDF5 keeps what it allocated for that file, and its
// shutdown at exit is off (see prepareHdf5): HDF5's memory, not a leak of ours. LeakSanitizer
// takes its suppressions from this function in every program that links the recorder.
#if CRISP_ADDRESS_SANITIZER
extern "C" const char* __lsan_default_suppressions() { return "leak:libhdf5_serial.so\n"; }
#endif

namespace crisp::record {
namespace {

// The innermost message of HDF5's error stack (HDF5's own printing is turned off).
std::string hdf5Error() {
  std::string message;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_DOWNWARD,
      [](unsigned n, const H5E_error2_t* error, void* out) -> herr_t {
        auto& text = *static_cast<std::string*>(out);
        if (n == 0 && error->desc != nullptr) text = error->desc;
        return 0;
      },
      &message);
  H5Eclear2(H5E_DEFAULT);
  return message.empty() ? "unknown HDF5 error" : message;
}

// Errors become exceptions with a message, on each thread that calls HDF5 (a thread-safe
// HDF5 keeps the error settings per thread). And no library shutdown at exit: after a failed
// H5Fclose (a full disk) HDF5 1.10's own shutdown crashes on the file it still holds.
void prepareHdf5() {
  static const bool once = [] {
    H5dont_atexit();
    return true;
  }();
  (void)once;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

// An HDF5 id closed when it goes out of scope.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

struct Failure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

void check(bool ok, const std::string& what) {
  if (!ok) throw Failure(what + ": " + hdf5Error());
}

void writeScalarAttribute(hid_t object, const char* name, hid_t file_type, hid_t memory_type,
                          const void* value) {
  H5E_BEGIN_TRY { H5Adelete(object, name); }
  H5E_END_TRY;
  Handle space(H5Screate(H5S_SCALAR), H5Sclose);
  Handle attribute(H5Acreate2(object, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT),
                   H5Aclose);
  check(attribute.ok() && H5Awrite(attribute.get(), memory_type, value) >= 0,
        std::string("attribute ") + name);
}

void writeInt(hid_t object, const char* name, std::int64_t value) {
  writeScalarAttribute(object, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &value);
}

void writeDouble(hid_t object, const char* name, double value) {
  writeScalarAttribute(object, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value);
}

// A variable-length UTF-8 string, which h5py reads back as str (as robomimic writes it).
void writeString(hid_t object, const char* name, const std::string& value) {
  Handle type(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(type.get(), H5T_VARIABLE);
  H5Tset_cset(type.get(), H5T_CSET_UTF8);
  const char* text = value.c_str();
  writeScalarAttribute(object, name, type.get(), type.get(), &text);
}

// A (rows, columns) dataset (columns 0: one dimension) of the values from each sample.
template <typename T>
void writeColumns(hid_t group, const char* name, const std::vector<loop::TickRecord>& samples,
                  int columns, const std::function<T(const loop::TickRecord&, int)>& value) {
  const bool matrix = columns > 0;
  const int width = matrix ? columns : 1;
  std::vector<T> buffer;
  buffer.reserve(samples.size() * static_cast<std::size_t>(width));
  for (const loop::TickRecord& r : samples)
    for (int c = 0; c < width; ++c) buffer.push_back(value(r, c));
  const hsize_t dims[2] = {samples.size(), static_cast<hsize_t>(width)};
  Handle space(H5Screate_simple(matrix ? 2 : 1, dims, nullptr), H5Sclose);
  hid_t file_type = H5T_IEEE_F64LE, memory_type = H5T_NATIVE_DOUBLE;
  if constexpr (std::is_same_v<T, std::uint8_t>) {
    file_type = H5T_STD_U8LE;
    memory_type = H5T_NATIVE_UINT8;
  } else if constexpr (std::is_same_v<T, std::uint64_t>) {
    file_type = H5T_STD_U64LE;
    memory_type = H5T_NATIVE_UINT64;
  }
  Handle dataset(
      H5Dcreate2(group, name, file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
      H5Dclose);
  check(dataset.ok() && (buffer.empty() || H5Dwrite(dataset.get(), memory_type, H5S_ALL, H5S_ALL,
                                                    H5P_DEFAULT, buffer.data()) >= 0),
        std::string("dataset ") + name);
}

// Frames (N, H, W, 3) uint8, one frame a chunk (a reader takes frames one at a time), deflated.
void writeFrames(hid_t group, const ImageStream& stream, std::size_t frames,
                 const std::vector<std::uint8_t>& pixels) {
  const std::string name = stream.name + "_image";
  check(pixels.size() == frames * stream.bytes(), "dataset " + name + " (frames)");
  const hsize_t dims[4] = {frames, static_cast<hsize_t>(stream.height),
                           static_cast<hsize_t>(stream.width), 3};
  Handle space(H5Screate_simple(4, dims, nullptr), H5Sclose);
  Handle properties(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (frames > 0) {
    const hsize_t chunk[4] = {1, dims[1], dims[2], 3};
    // Level 4: most of level 9's size at a fraction of its time (rendered frames have large
    // flat areas).
    check(H5Pset_chunk(properties.get(), 4, chunk) >= 0 && H5Pset_deflate(properties.get(), 4) >= 0,
          "dataset " + name + " (chunks)");
  }
  Handle dataset(H5Dcreate2(group, name.c_str(), H5T_STD_U8LE, space.get(), H5P_DEFAULT,
                            properties.get(), H5P_DEFAULT),
                 H5Dclose);
  check(dataset.ok() && (frames == 0 || H5Dwrite(dataset.get(), H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL,
                                                 H5P_DEFAULT, pixels.data()) >= 0),
        "dataset " + name);
}

// The loop's every tick (control/<column>), one 1-D dataset per column of the log CSV under the
// CSV's name, deflated in chunks of a few seconds.
void writeControl(hid_t demo, const std::vector<loop::TickRecord>& rows, int dof, bool gripper,
                  std::uint64_t lost) {
  Handle group(H5Gcreate2(demo, "control", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
  check(group.ok(), "group control");
  const hsize_t count = rows.size();
  Handle space(H5Screate_simple(1, &count, nullptr), H5Sclose);
  Handle properties(H5Pcreate(H5P_DATASET_CREATE), H5Pclose);
  if (count > 0) {
    const hsize_t chunk = std::min<hsize_t>(count, 4096);
    // Byte shuffle first: a column's doubles differ in their low bytes, so that deflate at its
    // fastest level finds the high ones repeated.
    check(H5Pset_chunk(properties.get(), 1, &chunk) >= 0 && H5Pset_shuffle(properties.get()) >= 0 &&
              H5Pset_deflate(properties.get(), 1) >= 0,
          "group control (chunks)");
  }
  std::string columns;
  std::vector<double> values(rows.size());
  std::vector<std::uint64_t> ticks(rows.size());
  std::vector<std::uint32_t> flags(rows.size());
  std::vector<std::uint8_t> grasps(rows.size());
  for (const LogColumn& column : kLogColumns) {
    if (column.gripper_only && !gripper) continue;  // as the log CSV of a robot without one
    for (int j = 0; j < (column.per_joint ? dof : 1); ++j) {
      const std::string name = logColumnName(column.field, j);
      columns += (columns.empty() ? "" : ",") + name;
      hid_t file_type = H5T_IEEE_F64LE, memory_type = H5T_NATIVE_DOUBLE;
      const void* buffer = values.data();
      if (column.field == LogField::kTick) {
        for (std::size_t i = 0; i < rows.size(); ++i) ticks[i] = rows[i].tick;
        file_type = H5T_STD_U64LE;
        memory_type = H5T_NATIVE_UINT64;
        buffer = ticks.data();
      } else if (column.field == LogField::kFlags) {
        for (std::size_t i = 0; i < rows.size(); ++i) flags[i] = rows[i].flags;
        file_type = H5T_STD_U32LE;
        memory_type = H5T_NATIVE_UINT32;
        buffer = flags.data();
      } else if (column.field == LogField::kGripperGrasp) {  // as obs/gripper_grasp
        for (std::size_t i = 0; i < rows.size(); ++i)
          grasps[i] = static_cast<std::uint8_t>(rows[i].gripper_grasp);
        file_type = H5T_STD_U8LE;
        memory_type = H5T_NATIVE_UINT8;
        buffer = grasps.data();
      } else {
        for (std::size_t i = 0; i < rows.size(); ++i)
          values[i] = loop::logValue(rows[i], column.field, j);
      }
      Handle dataset(H5Dcreate2(group.get(), name.c_str(), file_type, space.get(), H5P_DEFAULT,
                                properties.get(), H5P_DEFAULT),
                     H5Dclose);
      check(dataset.ok() && (count == 0 || H5Dwrite(dataset.get(), memory_type, H5S_ALL, H5S_ALL,
                                                    H5P_DEFAULT, buffer) >= 0),
            "dataset control/" + name);
    }
  }
  writeString(group.get(), "columns", columns);
  writeInt(group.get(), "rows_lost", static_cast<std::int64_t>(lost));
}

using Record = loop::TickRecord;
void writeMatrix(hid_t group, const char* name, const std::vector<Record>& samples, int columns,
                 const std::function<double(const Record&, int)>& value) {
  writeColumns<double>(group, name, samples, columns, value);
}

}  // namespace

const std::vector<std::string>& observationKeys() {
  static const std::vector<std::string> keys = {
      "joint_positions", "joint_velocities", "joint_torques", "joint_torques_commanded", "ee_pos",
      "ee_quat",         "target_pos",       "target_quat",   "external_wrench"};
  return keys;
}

std::vector<std::string> observationKeys(const EpisodeLayout& layout) {
  std::vector<std::string> keys = observationKeys();
  if (layout.gripper)
    keys.insert(keys.end(), {"gripper_opening", "gripper_force", "gripper_grasp"});
  if (layout.object) keys.emplace_back("object_pose");
  for (const ImageStream& stream : layout.images) keys.push_back(stream.name + "_image");
  return keys;
}

std::vector<std::string> actionColumns(const EpisodeLayout& layout) {
  std::vector<std::string> columns = {"x", "y", "z", "qx", "qy", "qz", "qw"};
  if (layout.gripper) columns.emplace_back("gripper");
  return columns;
}

EpisodeFile::EpisodeFile(const std::string& path, const std::string& env_args_json, int dof)
    : EpisodeFile(path, env_args_json, EpisodeLayout{dof, false, 0.0, 0.08, false, {}, false}) {}

EpisodeFile::EpisodeFile(const std::string& path, const std::string& env_args_json,
                         const EpisodeLayout& layout)
    : path_(path), layout_(layout) {
  prepareHdf5();
  file_ = H5Fcreate(path.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, H5P_DEFAULT);
  if (file_ < 0)
    throw std::runtime_error("cannot create the episode file " + path + ": " + hdf5Error());
  try {
    data_ = H5Gcreate2(file_, "data", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    check(data_ >= 0, "group data");
    writeInt(data_, "total", 0);
    writeString(data_, "env_args", env_args_json);
    check(H5Fflush(file_, H5F_SCOPE_GLOBAL) >= 0, "flush");
  } catch (const Failure& e) {
    close();
    throw std::runtime_error("cannot write the episode file " + path + ": " + e.what());
  }
}

EpisodeFile::~EpisodeFile() {
  try {
    close();
  } catch (...) {
  }
}

std::string EpisodeFile::writeDemo(const std::vector<Record>& samples,
                                   std::uint64_t samples_expected, double fps,
                                   const std::vector<std::vector<std::uint8_t>>& images,
                                   const std::vector<std::vector<double>>& image_times,
                                   const std::vector<std::vector<std::uint8_t>>& image_stale,

                                   const std::vector<Record>& control, std::uint64_t control_lost) {
  prepareHdf5();
  const std::string name = "demo_" + std::to_string(next_demo_++);
  if (file_ < 0) throw std::runtime_error("the episode file " + path_ + " is closed");
  try {
    Handle demo(H5Gcreate2(data_, name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    check(demo.ok(), "group " + name);
    Handle obs(H5Gcreate2(demo.get(), "obs", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), H5Gclose);
    check(obs.ok(), "group obs");
    const int n = layout_.dof;
    const hid_t o = obs.get();
    writeMatrix(o, "joint_positions", samples, n, [](const Record& r, int i) { return r.q[i]; });
    writeMatrix(o, "joint_velocities", samples, n, [](const Record& r, int i) { return r.qd[i]; });
    writeMatrix(o, "joint_torques", samples, n, [](const Record& r, int i) { return r.tau[i]; });
    writeMatrix(o, "joint_torques_commanded", samples, n,
                [](const Record& r, int i) { return r.tau_cmd[i]; });
    writeMatrix(o, "ee_pos", samples, 3, [](const Record& r, int i) { return r.ee_position[i]; });
    writeMatrix(o, "ee_quat", samples, 4,
                [](const Record& r, int i) { return r.ee_quaternion[i]; });
    writeMatrix(o, "target_pos", samples, 3,
                [](const Record& r, int i) { return r.target_position[i]; });
    writeMatrix(o, "target_quat", samples, 4,
                [](const Record& r, int i) { return r.target_quaternion[i]; });
    writeMatrix(o, "external_wrench", samples, 6,
                [](const Record& r, int i) { return r.external_wrench[i]; });
    if (layout_.gripper) {
      writeMatrix(o, "gripper_opening", samples, 1,
                  [](const Record& r, int) { return r.gripper_opening; });
      writeMatrix(o, "gripper_force", samples, 1,
                  [](const Record& r, int) { return r.gripper_force; });
      writeColumns<std::uint8_t>(o, "gripper_grasp", samples, 1, [](const Record& r, int) {
        return static_cast<std::uint8_t>(r.gripper_grasp);
      });
      Handle grasp(H5Dopen2(o, "gripper_grasp", H5P_DEFAULT), H5Dclose);
      check(grasp.ok(), "dataset gripper_grasp");
      writeString(grasp.get(), "states", "0 none, 1 moving, 2 reached, 3 held, 4 lost");
    }
    if (layout_.object)
      writeMatrix(o, "object_pose", samples, 7, [](const Record& r, int i) {
        return i < 3 ? r.object_position[i] : r.object_quaternion[i - 3];
      });
    const hid_t d = demo.get();
    if (!layout_.images.empty()) {
      check(images.size() == layout_.images.size(), "the images of " + name);
      Handle stamps(H5Gcreate2(d, "image_timestamps", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                    H5Gclose);
      check(stamps.ok(), "group image_timestamps");
      for (std::size_t i = 0; i < images.size(); ++i) {
        const ImageStream& stream = layout_.images[i];
        writeFrames(o, stream, samples.size(), images[i]);
        // A sample's index from its place in the vector (the columns are written in order).
        const Record* first = samples.data();
        const bool own_times = i < image_times.size();
        check(!own_times || image_times[i].size() == samples.size(),
              "the image timestamps of " + stream.name);
        writeMatrix(stamps.get(), stream.name.c_str(), samples, 0,
                    [&, own_times](const Record& r, int) {
                      return own_times ? image_times[i][&r - first] : r.t;
                    });
        Handle dataset(H5Dopen2(o, (stream.name + "_image").c_str(), H5P_DEFAULT), H5Dclose);
        check(dataset.ok(), "dataset " + stream.name + "_image");
        writeString(dataset.get(), "source", stream.source);
        if (!stream.marks_stale) continue;
        const bool own_stale = i < image_stale.size();
        check(!own_stale || image_stale[i].size() == samples.size(),
              "the stale marks of " + stream.name);
        std::int64_t stale = 0;
        if (own_stale) stale = std::count(image_stale[i].begin(), image_stale[i].end(), 1);
        writeColumns<std::uint8_t>(o, (stream.name + "_image_stale").c_str(), samples, 0,
                                   [&, own_stale](const Record& r, int) -> std::uint8_t {
                                     return own_stale ? image_stale[i][&r - first] : 0;
                                   });
        writeInt(dataset.get(), "stale_samples", stale);
        writeDouble(dataset.get(), "max_image_delay_s", stream.max_image_delay_s);
      }
    }
    if (layout_.control) writeControl(d, control, layout_.dof, layout_.gripper, control_lost);
    const double span = layout_.gripper_opening_max - layout_.gripper_opening_min;
    const double closed = layout_.gripper_opening_min;
    writeMatrix(d, "actions", samples, layout_.gripper ? 8 : 7,
                [span, closed](const Record& r, int i) {
                  if (i == 7) return span > 0.0 ? (r.gripper_target - closed) / span : 0.0;
                  return i < 3 ? r.target_position[i] : r.target_quaternion[i - 3];
                });
    writeMatrix(d, "rewards", samples, 0, [](const Record&, int) { return 0.0; });
    const std::uint64_t last_tick = samples.empty() ? 0 : samples.back().tick;
    writeColumns<std::uint8_t>(d, "dones", samples, 0, [last_tick](const Record& r, int) {
      return static_cast<std::uint8_t>(r.tick == last_tick ? 1 : 0);
    });
    writeMatrix(d, "timestamps", samples, 0, [](const Record& r, int) { return r.t; });
    writeColumns<std::uint64_t>(d, "ticks", samples, 0,
                                [](const Record& r, int) { return r.tick; });
    writeInt(d, "num_samples", static_cast<std::int64_t>(samples.size()));
    writeInt(d, "samples_expected", static_cast<std::int64_t>(samples_expected));
    writeInt(d, "start_tick", samples.empty() ? 0 : static_cast<std::int64_t>(samples[0].tick));
    writeDouble(d, "fps", fps);
    writeInt(data_, "total", static_cast<std::int64_t>(total_ + samples.size()));
    check(H5Fflush(file_, H5F_SCOPE_GLOBAL) >= 0, "flush");
  } catch (const Failure& e) {
    H5E_BEGIN_TRY { H5Ldelete(data_, name.c_str(), H5P_DEFAULT); }  // no half-written demo
    H5E_END_TRY;
    throw std::runtime_error("writing " + name + " to " + path_ + " failed: " + e.what());
  }
  total_ += samples.size();
  ++demos_;
  return name;
}

void EpisodeFile::close() {
  prepareHdf5();
  if (data_ >= 0) H5Gclose(data_);
  data_ = -1;
  if (file_ < 0) return;
  const herr_t closed = H5Fclose(file_);
  file_ = -1;
  if (closed < 0)
    throw std::runtime_error("closing the episode file " + path_ + " failed: " + hdf5Error());
}

}  // namespace crisp::record
