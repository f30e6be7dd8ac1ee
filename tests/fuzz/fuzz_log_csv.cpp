// The log CSV reader of identify (readJointLog), for a 2-joint robot: any file either reads
// into a log of finite samples in time order, or throws LogError naming the file.
// readJointLog takes a path: the input goes into a memfd, read back as /proc/self/fd/N.
#include <sys/mman.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "crisp/identify/joint_log.hpp"
#include "fuzz_support.hpp"

namespace {

const std::string& memoryFile() {
  static const std::string path = [] {
    const int fd = ::memfd_create("fuzz_log.csv", 0);
    CRISP_FUZZ_CHECK(fd >= 0);
    return "/proc/self/fd/" + std::to_string(fd);
  }();
  return path;
}

int memoryFileDescriptor() { return std::stoi(memoryFile().substr(14)); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const int fd = memoryFileDescriptor();
  CRISP_FUZZ_CHECK(::ftruncate(fd, 0) == 0);
  std::size_t written = 0;
  while (written < size) {
    const ssize_t n = ::pwrite(fd, data + written, size - written, static_cast<off_t>(written));
    CRISP_FUZZ_CHECK(n > 0);
    written += static_cast<std::size_t>(n);
  }
  crisp::identify::LogReadOptions options;
  options.dof = 2;
  options.robot_name = "fuzz";
  options.minimum_samples = 2;
  try {
    const crisp::identify::JointLog log = crisp::identify::readJointLog(memoryFile(), options);
    CRISP_FUZZ_CHECK(log.dof == 2 && log.samples() >= 2);
    CRISP_FUZZ_CHECK(log.q_values.size() == 2 * log.samples());
    CRISP_FUZZ_CHECK(log.qd_values.size() == 2 * log.samples());
    CRISP_FUZZ_CHECK(log.tau_values.size() == 2 * log.samples());
    CRISP_FUZZ_CHECK(log.samples() + log.repeats_dropped == log.rows);
    for (std::size_t i = 0; i < log.samples(); ++i) {
      CRISP_FUZZ_CHECK(std::isfinite(log.t[i]));
      if (i > 0) CRISP_FUZZ_CHECK(log.t[i] >= log.t[i - 1]);
    }
    CRISP_FUZZ_CHECK(log.q().allFinite() && log.qd().allFinite() && log.tau().allFinite());
  } catch (const crisp::identify::LogError& error) {
    CRISP_FUZZ_CHECK(std::string(error.what()).find(memoryFile()) != std::string::npos);
  }
  return 0;
}
