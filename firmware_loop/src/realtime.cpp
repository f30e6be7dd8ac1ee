#include "crisp/loop/realtime.hpp"

#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace crisp::loop {
namespace {

std::string limitText(int resource) {
  rlimit limit{};
  if (getrlimit(resource, &limit) != 0) return "unknown";
  if (limit.rlim_cur == RLIM_INFINITY) return "unlimited";
  return std::to_string(limit.rlim_cur);
}

const char* kLimitsAdvice =
    "to allow it, give your user real-time limits in /etc/security/limits.conf (e.g. "
    "'@realtime - rtprio 98' and '@realtime - memlock unlimited', add yourself to the group "
    "realtime and log in again), or run as root; in a container also start it with "
    "--cap-add=SYS_NICE --ulimit rtprio=99 --ulimit memlock=-1";

}  // namespace

void lockMemory(const RealtimeOptions& options, RealtimeReport& report) {
  report.mode = options.mode;
  if (options.mode == RealtimeMode::kOff || !options.lock_memory) return;
  // MCL_FUTURE under a small RLIMIT_MEMLOCK would make later allocations of other threads
  // fail; lock only when the limit cannot be hit.
  rlimit limit{};
  getrlimit(RLIMIT_MEMLOCK, &limit);
  if (geteuid() != 0 && limit.rlim_cur != RLIM_INFINITY) {
    report.problems.push_back("mlockall not attempted: the memlock limit is " +
                              limitText(RLIMIT_MEMLOCK) +
                              " bytes, so page faults may delay ticks; " + kLimitsAdvice);
    return;
  }
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    report.problems.push_back(std::string("mlockall refused (") + std::strerror(errno) +
                              "), so page faults may delay ticks; " + kLimitsAdvice);
    return;
  }
  report.memory_locked = true;
}

void applyThreadSettings(pthread_t thread, const RealtimeOptions& options, RealtimeReport& report) {
  report.mode = options.mode;
  if (options.mode == RealtimeMode::kOff) return;
  sched_param parameter{};
  parameter.sched_priority = options.priority;
  if (const int error = pthread_setschedparam(thread, SCHED_FIFO, &parameter); error != 0) {
    report.problems.push_back("SCHED_FIFO priority " + std::to_string(options.priority) +
                              " refused (" + std::strerror(error) + "; rtprio limit " +
                              limitText(RLIMIT_RTPRIO) +
                              "), the loop runs under the normal scheduler; " + kLimitsAdvice);
  } else {
    report.fifo = true;
    report.priority = options.priority;
  }
  if (options.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(options.cpu, &set);
    if (const int error = pthread_setaffinity_np(thread, sizeof set, &set); error != 0) {
      report.problems.push_back("CPU affinity to CPU " + std::to_string(options.cpu) +
                                " refused (" + std::strerror(error) + "); this machine has " +
                                std::to_string(sysconf(_SC_NPROCESSORS_ONLN)) +
                                " CPUs online (0-based)");
    } else {
      report.cpu = options.cpu;
    }
  }
}

}  // namespace crisp::loop
