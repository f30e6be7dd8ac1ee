#include "log_audit.hpp"

#include <charconv>
#include <fstream>
#include <string_view>
#include <vector>

#include "crisp/control/controller.hpp"
#include "crisp/loop/tick_record.hpp"

namespace crisp::cli {
namespace {

// The field at `index` of a comma-separated line (no quoting in the log).
std::string_view field(std::string_view line, int index) {
  for (int i = 0; i < index; ++i) {
    const std::size_t comma = line.find(',');
    if (comma == std::string_view::npos) return {};
    line.remove_prefix(comma + 1);
  }
  return line.substr(0, line.find(','));
}

template <typename T>
bool parseNumber(std::string_view text, T& value) {
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc() && end == text.data() + text.size();
}

}  // namespace

LogAudit auditLog(const std::string& path) {
  LogAudit audit;
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line)) return audit;
  int flags_column = -1, tick_column = -1, column = 0;
  for (std::string_view header = line;; ++column) {
    const std::string_view name = header.substr(0, header.find(','));
    if (name == "flags") flags_column = column;
    if (name == "tick") tick_column = column;
    const std::size_t comma = header.find(',');
    if (comma == std::string_view::npos) break;
    header.remove_prefix(comma + 1);
  }
  if (flags_column < 0 || tick_column < 0) return audit;
  audit.readable = true;
  audit.ticks_contiguous = true;
  constexpr std::uint32_t kHoldFlags = loop::kLoopFlagWatchdogPose | loop::kLoopFlagWatchdogJoint;
  while (std::getline(in, line)) {
    std::uint64_t tick = 0;
    std::uint32_t flags = 0;
    if (!parseNumber(field(line, tick_column), tick) ||
        !parseNumber(field(line, flags_column), flags) || tick != audit.rows)
      audit.ticks_contiguous = false;
    const auto at = static_cast<std::int64_t>(tick);
    if ((flags & loop::kLoopFlagFault) && audit.first_fault_tick < 0) audit.first_fault_tick = at;
    if ((flags & kHoldFlags) && audit.first_hold_tick < 0) audit.first_hold_tick = at;
    if (flags & control::kFlagTorqueClamped) ++audit.torque_clamped_rows;
    if (flags & control::kFlagErrorClipped) ++audit.error_clipped_rows;
    ++audit.rows;
  }
  return audit;
}

}  // namespace crisp::cli
