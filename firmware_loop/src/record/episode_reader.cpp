#include "crisp/record/episode_reader.hpp"

#include <fmt/format.h>
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

namespace crisp::record {
namespace {

class ReadHandle {
 public:
  ReadHandle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~ReadHandle() {
    if (id_ >= 0) close_(id_);
  }
  ReadHandle(const ReadHandle&) = delete;
  ReadHandle& operator=(const ReadHandle&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

bool exists(hid_t group, const std::string& name) {
  return H5Lexists(group, name.c_str(), H5P_DEFAULT) > 0;
}

std::vector<hsize_t> shapeOf(hid_t dataset) {
  ReadHandle space(H5Dget_space(dataset), H5Sclose);
  const int rank = H5Sget_simple_extent_ndims(space.get());
  std::vector<hsize_t> dims(rank > 0 ? static_cast<std::size_t>(rank) : 0);
  if (rank > 0) H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr);
  return dims;
}

std::string shapeText(const std::vector<hsize_t>& dims) {
  std::string text = "(";
  for (std::size_t i = 0; i < dims.size(); ++i)
    text += (i > 0 ? ", " : "") + std::to_string(dims[i]);
  return text + ")";
}

// Reads a file's demo group: every dataset checked for shape and type before it is read.
class DemoReader {
 public:
  DemoReader(std::string path, hid_t group, std::string where)
      : path_(std::move(path)), group_(group), where_(std::move(where)) {}

  [[noreturn]] void fail(const std::string& dataset, const std::string& what) const {
    throw EpisodeReadError(fmt::format("{}: {}/{}: {}", path_, where_, dataset, what));
  }

  // (rows, columns) of numbers; columns 0: a vector of rows. Returns rows * columns values.
  std::vector<double> numbers(const std::string& name, std::size_t rows, std::size_t columns,
                              bool integers = false) const {
    if (!exists(group_, name)) fail(name, "missing (a crisp episode file has it)");
    ReadHandle dataset(H5Dopen2(group_, name.c_str(), H5P_DEFAULT), H5Dclose);
    if (!dataset.ok()) fail(name, "cannot be opened");
    const std::vector<hsize_t> dims = shapeOf(dataset.get());
    std::vector<hsize_t> expected = {rows};
    if (columns > 0) expected.push_back(columns);
    if (dims != expected)
      fail(name, "shape " + shapeText(dims) + ", expected " + shapeText(expected));
    ReadHandle type(H5Dget_type(dataset.get()), H5Tclose);
    const H5T_class_t kind = H5Tget_class(type.get());
    if (kind != H5T_FLOAT && !(integers && kind == H5T_INTEGER))
      fail(name, integers ? "not numbers" : "not floating-point numbers");
    std::vector<double> values(rows * std::max<std::size_t>(columns, 1));
    if (!values.empty() &&
        H5Dread(dataset.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
      fail(name, "cannot be read");
    return values;
  }

  std::vector<std::uint64_t> ticks(const std::string& name, std::size_t rows) const {
    if (!exists(group_, name)) fail(name, "missing (a crisp episode file has it)");
    ReadHandle dataset(H5Dopen2(group_, name.c_str(), H5P_DEFAULT), H5Dclose);
    const std::vector<hsize_t> dims = shapeOf(dataset.get());
    if (dims != std::vector<hsize_t>{rows})
      fail(name, "shape " + shapeText(dims) + ", expected (" + std::to_string(rows) + ")");
    ReadHandle type(H5Dget_type(dataset.get()), H5Tclose);
    if (H5Tget_class(type.get()) != H5T_INTEGER) fail(name, "not whole numbers");
    std::vector<std::uint64_t> values(rows);
    if (rows > 0 &&
        H5Dread(dataset.get(), H5T_NATIVE_UINT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
      fail(name, "cannot be read");
    return values;
  }

  // The first dimension of a dataset (the samples).
  std::size_t rows(const std::string& name) const {
    if (!exists(group_, name)) fail(name, "missing (a crisp episode file has it)");
    ReadHandle dataset(H5Dopen2(group_, name.c_str(), H5P_DEFAULT), H5Dclose);
    const std::vector<hsize_t> dims = shapeOf(dataset.get());
    if (dims.empty()) fail(name, "a scalar, expected one row per sample");
    return static_cast<std::size_t>(dims[0]);
  }

 private:
  std::string path_;
  hid_t group_;
  std::string where_;
};

double scalarAttribute(hid_t object, const char* name, double fallback) {
  if (H5Aexists(object, name) <= 0) return fallback;
  ReadHandle attribute(H5Aopen(object, name, H5P_DEFAULT), H5Aclose);
  double value = fallback;
  if (!attribute.ok() || H5Aread(attribute.get(), H5T_NATIVE_DOUBLE, &value) < 0) return fallback;
  return value;
}

std::string stringAttribute(hid_t object, const char* name) {
  if (H5Aexists(object, name) <= 0) return {};
  ReadHandle attribute(H5Aopen(object, name, H5P_DEFAULT), H5Aclose);
  ReadHandle type(H5Aget_type(attribute.get()), H5Tclose);
  if (H5Tget_class(type.get()) != H5T_STRING) return {};
  if (H5Tis_variable_str(type.get()) > 0) {
    ReadHandle memory(H5Tcopy(H5T_C_S1), H5Tclose);
    H5Tset_size(memory.get(), H5T_VARIABLE);
    H5Tset_cset(memory.get(), H5Tget_cset(type.get()));
    char* text = nullptr;
    if (H5Aread(attribute.get(), memory.get(), &text) < 0 || text == nullptr) return {};
    std::string value(text);
    H5free_memory(text);
    return value;
  }
  std::string value(H5Tget_size(type.get()), '\0');
  if (H5Aread(attribute.get(), type.get(), value.data()) < 0) return {};
  value.resize(std::strlen(value.c_str()));
  return value;
}

std::vector<std::string> childNames(hid_t group) {
  std::vector<std::string> names;
  H5Literate(
      group, H5_INDEX_NAME, H5_ITER_NATIVE, nullptr,
      [](hid_t, const char* name, const H5L_info_t*, void* out) -> herr_t {
        static_cast<std::vector<std::string>*>(out)->push_back(name);
        return 0;
      },
      &names);
  return names;
}

// demo_N in the order of N.
std::vector<std::string> demoNames(hid_t data) {
  std::vector<std::pair<long, std::string>> numbered;
  for (const std::string& name : childNames(data)) {
    if (name.rfind("demo_", 0) != 0) continue;
    char* end = nullptr;
    const long n = std::strtol(name.c_str() + 5, &end, 10);
    if (end != nullptr && *end == '\0' && name.size() > 5) numbered.emplace_back(n, name);
  }
  std::sort(numbered.begin(), numbered.end());
  std::vector<std::string> names;
  for (auto& [n, name] : numbered) names.push_back(name);
  return names;
}

hid_t openFile(const std::string& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  if (!std::filesystem::is_regular_file(path)) throw EpisodeReadError(path + ": no such file");
  if (H5Fis_hdf5(path.c_str()) <= 0)
    throw EpisodeReadError(path + ": not an HDF5 file (an episode file of crisp record is one)");
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (file < 0) throw EpisodeReadError(path + ": HDF5 cannot open it");
  return file;
}

}  // namespace

EpisodeDemo readEpisodeDemo(const std::string& path, const std::string& demo) {
  ReadHandle file(openFile(path), H5Fclose);
  if (!exists(file.get(), "data"))
    throw EpisodeReadError(path + ": no group /data: not an episode file of crisp record");
  ReadHandle data(H5Gopen2(file.get(), "data", H5P_DEFAULT), H5Gclose);
  EpisodeDemo out;
  out.env_args = stringAttribute(data.get(), "env_args");
  if (out.env_args.empty())
    throw EpisodeReadError(path + ": /data has no env_args attribute (crisp writes one)");
  out.demos = demoNames(data.get());
  if (out.demos.empty()) throw EpisodeReadError(path + ": /data has no demo (no episode saved)");
  out.demo = demo.empty() ? out.demos.front() : demo;
  if (std::find(out.demos.begin(), out.demos.end(), out.demo) == out.demos.end()) {
    std::string list;
    for (const std::string& name : out.demos) list += (list.empty() ? "" : ", ") + name;
    throw EpisodeReadError(
        fmt::format("{}: no demo '{}' in /data (it has {})", path, out.demo, list));
  }
  ReadHandle group(H5Gopen2(data.get(), out.demo.c_str(), H5P_DEFAULT), H5Gclose);
  const std::string where = "/data/" + out.demo;
  out.fps = scalarAttribute(group.get(), "fps", 0.0);
  if (!exists(group.get(), "obs"))
    throw EpisodeReadError(
        fmt::format("{}: {}/obs: missing (a crisp episode file has it)", path, where));
  ReadHandle obs(H5Gopen2(group.get(), "obs", H5P_DEFAULT), H5Gclose);
  const DemoReader top(path, group.get(), where);
  const DemoReader o(path, obs.get(), where + "/obs");
  const std::size_t n = top.rows("timestamps");
  {
    ReadHandle q(H5Dopen2(obs.get(), "joint_positions", H5P_DEFAULT), H5Dclose);
    if (!q.ok()) o.fail("joint_positions", "missing (a crisp episode file has it)");
    const std::vector<hsize_t> dims = shapeOf(q.get());
    if (dims.size() != 2 || dims[1] == 0 || dims[1] > static_cast<hsize_t>(kMaxDof))
      o.fail("joint_positions", "shape " + shapeText(dims) +
                                    ", expected (samples, joints) of 1 to " +
                                    std::to_string(kMaxDof) + " joints");
    out.dof = static_cast<int>(dims[1]);
  }
  const auto dof = static_cast<std::size_t>(out.dof);
  const std::vector<double> t = top.numbers("timestamps", n, 0);
  const std::vector<std::uint64_t> ticks = top.ticks("ticks", n);
  const std::vector<double> q = o.numbers("joint_positions", n, dof);
  const std::vector<double> qd = o.numbers("joint_velocities", n, dof);
  const std::vector<double> tau = o.numbers("joint_torques", n, dof);
  const std::vector<double> tau_cmd = o.numbers("joint_torques_commanded", n, dof);
  const std::vector<double> ee_pos = o.numbers("ee_pos", n, 3);
  const std::vector<double> ee_quat = o.numbers("ee_quat", n, 4);
  const std::vector<double> target_pos = o.numbers("target_pos", n, 3);
  const std::vector<double> target_quat = o.numbers("target_quat", n, 4);
  const std::vector<double> wrench = o.numbers("external_wrench", n, 6);
  out.gripper = exists(obs.get(), "gripper_opening");
  std::vector<double> opening, force, grasp;
  if (out.gripper) {
    opening = o.numbers("gripper_opening", n, 1);
    force = o.numbers("gripper_force", n, 1);
    grasp = o.numbers("gripper_grasp", n, 1, true);
  }
  out.object = exists(obs.get(), "object_pose");
  std::vector<double> object;
  if (out.object) object = o.numbers("object_pose", n, 7);
  for (const std::string& name : childNames(obs.get())) {
    const std::string suffix = "_image";
    if (name.size() <= suffix.size() ||
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    ReadHandle images(H5Dopen2(obs.get(), name.c_str(), H5P_DEFAULT), H5Dclose);
    const std::vector<hsize_t> dims = shapeOf(images.get());
    if (dims.size() != 4 || dims[0] != n || dims[3] != 3)
      o.fail(name, "shape " + shapeText(dims) + ", expected (" + std::to_string(n) +
                       ", height, width, 3)");
    out.images.push_back({name.substr(0, name.size() - suffix.size()), static_cast<int>(dims[2]),
                          static_cast<int>(dims[1])});
  }

  out.samples.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    loop::TickRecord& r = out.samples[i];
    r.dof = out.dof;
    r.tick = ticks[i];
    r.t = t[i];
    for (std::size_t j = 0; j < dof; ++j) {
      r.q[j] = q[i * dof + j];
      r.qd[j] = qd[i * dof + j];
      r.tau[j] = tau[i * dof + j];
      r.tau_cmd[j] = tau_cmd[i * dof + j];
    }
    for (int k = 0; k < 3; ++k) {
      r.ee_position[k] = ee_pos[i * 3 + k];
      r.target_position[k] = target_pos[i * 3 + k];
    }
    for (int k = 0; k < 4; ++k) {
      r.ee_quaternion[k] = ee_quat[i * 4 + k];
      r.target_quaternion[k] = target_quat[i * 4 + k];
    }
    for (int k = 0; k < 6; ++k) r.external_wrench[k] = wrench[i * 6 + k];
    const Eigen::Vector3d dp(r.target_position[0] - r.ee_position[0],
                             r.target_position[1] - r.ee_position[1],
                             r.target_position[2] - r.ee_position[2]);
    r.position_error = dp.norm();
    const Eigen::Quaterniond qt(r.target_quaternion[3], r.target_quaternion[0],
                                r.target_quaternion[1], r.target_quaternion[2]);
    const Eigen::Quaterniond qe(r.ee_quaternion[3], r.ee_quaternion[0], r.ee_quaternion[1],
                                r.ee_quaternion[2]);
    const Eigen::Quaterniond d = qt * qe.conjugate();
    r.rotation_error = 2.0 * std::atan2(d.vec().norm(), std::abs(d.w()));
    if (out.gripper) {
      r.flags |= loop::kLoopFlagGripper;
      r.gripper_opening = opening[i];
      r.gripper_force = force[i];
      r.gripper_target = NAN;  // the action's column is normalized; the page shows the opening
      r.gripper_grasp = static_cast<std::uint32_t>(grasp[i]);
    }
    if (out.object) {
      r.flags |= loop::kLoopFlagObject;
      for (int k = 0; k < 3; ++k) r.object_position[k] = object[i * 7 + k];
      for (int k = 0; k < 4; ++k) r.object_quaternion[k] = object[i * 7 + 3 + k];
    }
  }
  return out;
}

void readEpisodeImage(const std::string& path, const std::string& demo, const ImageStream& stream,
                      std::size_t index, std::uint8_t* rgb) {
  ReadHandle file(openFile(path), H5Fclose);
  const std::string name = "/data/" + demo + "/obs/" + stream.name + "_image";
  ReadHandle dataset(H5Dopen2(file.get(), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (!dataset.ok()) throw EpisodeReadError(path + ": " + name + ": missing");
  ReadHandle space(H5Dget_space(dataset.get()), H5Sclose);
  const hsize_t start[4] = {index, 0, 0, 0};
  const hsize_t count[4] = {1, static_cast<hsize_t>(stream.height),
                            static_cast<hsize_t>(stream.width), 3};
  ReadHandle memory(H5Screate_simple(4, count, nullptr), H5Sclose);
  if (H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr) < 0 ||
      H5Dread(dataset.get(), H5T_NATIVE_UINT8, memory.get(), space.get(), H5P_DEFAULT, rgb) < 0)
    throw EpisodeReadError(fmt::format("{}: {}: frame {} cannot be read", path, name, index));
}

}  // namespace crisp::record
