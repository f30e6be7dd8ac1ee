#include "crisp/can/mit_codec.hpp"

#include <algorithm>
#include <cmath>

namespace crisp::can {
namespace {

std::uint32_t maxCount(int bits) noexcept { return (1u << bits) - 1u; }

bool isSpecialPattern(const FrameData& data) noexcept {
  for (int i = 0; i < 7; ++i) {
    if (data[i] != 0xFF) return false;
  }
  return data[7] >= 0xFB && data[7] <= 0xFE;
}

}  // namespace

std::uint32_t floatToUint(double x, double min, double max, int bits) noexcept {
  const std::uint32_t top = maxCount(bits);
  if (std::isnan(x)) x = 0.5 * (min + max);
  x = std::clamp(x, min, max);
  const double scaled = (x - min) * static_cast<double>(top) / (max - min);
  const auto value = static_cast<std::uint32_t>(scaled);  // truncation, as the vendors do
  return std::min(value, top);
}

double uintToFloat(std::uint32_t value, double min, double max, int bits) noexcept {
  return min + static_cast<double>(value) * (max - min) / static_cast<double>(maxCount(bits));
}

double quantum(double min, double max, int bits) noexcept {
  return (max - min) / static_cast<double>(maxCount(bits));
}

FrameData encodeCommand(const MitCommand& command, const MitLimits& limits) noexcept {
  const std::uint32_t p = floatToUint(command.p, -limits.p_max, limits.p_max, kPositionBits);
  const std::uint32_t v = floatToUint(command.v, -limits.v_max, limits.v_max, kVelocityBits);
  const std::uint32_t kp = floatToUint(command.kp, 0.0, limits.kp_max, kGainBits);
  const std::uint32_t kd = floatToUint(command.kd, 0.0, limits.kd_max, kGainBits);
  std::uint32_t t = floatToUint(command.t, -limits.t_max, limits.t_max, kTorqueBits);
  FrameData data;
  const auto pack = [&] {
    data[0] = static_cast<std::uint8_t>(p >> 8);
    data[1] = static_cast<std::uint8_t>(p & 0xFF);
    data[2] = static_cast<std::uint8_t>(v >> 4);
    data[3] = static_cast<std::uint8_t>(((v & 0xF) << 4) | (kp >> 8));
    data[4] = static_cast<std::uint8_t>(kp & 0xFF);
    data[5] = static_cast<std::uint8_t>(kd >> 4);
    data[6] = static_cast<std::uint8_t>(((kd & 0xF) << 4) | (t >> 8));
    data[7] = static_cast<std::uint8_t>(t & 0xFF);
  };
  pack();
  if (isSpecialPattern(data)) {
    // t = 0xFFB..0xFFE here; 0xFFA is the nearest torque that is not a special frame.
    t = 0xFFA;
    pack();
  }
  return data;
}

MitCommand decodeCommand(const FrameData& data, const MitLimits& limits) noexcept {
  const std::uint32_t p = (std::uint32_t{data[0]} << 8) | data[1];
  const std::uint32_t v = (std::uint32_t{data[2]} << 4) | (data[3] >> 4);
  const std::uint32_t kp = ((std::uint32_t{data[3]} & 0xF) << 8) | data[4];
  const std::uint32_t kd = (std::uint32_t{data[5]} << 4) | (data[6] >> 4);
  const std::uint32_t t = ((std::uint32_t{data[6]} & 0xF) << 8) | data[7];
  MitCommand command;
  command.p = uintToFloat(p, -limits.p_max, limits.p_max, kPositionBits);
  command.v = uintToFloat(v, -limits.v_max, limits.v_max, kVelocityBits);
  command.kp = uintToFloat(kp, 0.0, limits.kp_max, kGainBits);
  command.kd = uintToFloat(kd, 0.0, limits.kd_max, kGainBits);
  command.t = uintToFloat(t, -limits.t_max, limits.t_max, kTorqueBits);
  return command;
}

FrameData encodeSpecial(SpecialFrame frame) noexcept {
  FrameData data;
  data.fill(0xFF);
  data[7] = static_cast<std::uint8_t>(frame);
  return data;
}

std::optional<SpecialFrame> decodeSpecial(const FrameData& data) noexcept {
  if (!isSpecialPattern(data)) return std::nullopt;
  return static_cast<SpecialFrame>(data[7]);
}

const char* specialFrameName(SpecialFrame frame) noexcept {
  switch (frame) {
    case SpecialFrame::kClearError:
      return "clear error";
    case SpecialFrame::kEnterMotorMode:
      return "enter motor mode";
    case SpecialFrame::kExitMotorMode:
      return "exit motor mode";
    case SpecialFrame::kSetZero:
      return "set zero";
  }
  return "special";
}

MitReply decodeReply(const FrameData& data, MotorFamily family, const MitLimits& limits) noexcept {
  const std::uint32_t p = (std::uint32_t{data[1]} << 8) | data[2];
  const std::uint32_t v = (std::uint32_t{data[3]} << 4) | (data[4] >> 4);
  const std::uint32_t t = ((std::uint32_t{data[4]} & 0xF) << 8) | data[5];
  MitReply reply;
  reply.p = uintToFloat(p, -limits.p_max, limits.p_max, kPositionBits);
  reply.v = uintToFloat(v, -limits.v_max, limits.v_max, kVelocityBits);
  reply.t = uintToFloat(t, -limits.t_max, limits.t_max, kTorqueBits);
  reply.temperature = data[6];
  if (family == MotorFamily::kDamiao) {
    reply.id = data[0] & 0x0F;
    reply.status = data[0] >> 4;
    reply.rotor_temperature = data[7];
  } else {
    reply.id = data[0];
    reply.status = data[7];
  }
  return reply;
}

FrameData encodeReply(const MitReply& reply, MotorFamily family, const MitLimits& limits) noexcept {
  const std::uint32_t p = floatToUint(reply.p, -limits.p_max, limits.p_max, kPositionBits);
  const std::uint32_t v = floatToUint(reply.v, -limits.v_max, limits.v_max, kVelocityBits);
  const std::uint32_t t = floatToUint(reply.t, -limits.t_max, limits.t_max, kTorqueBits);
  const auto byte = [](int value) { return static_cast<std::uint8_t>(std::clamp(value, 0, 255)); };
  FrameData data;
  data[1] = static_cast<std::uint8_t>(p >> 8);
  data[2] = static_cast<std::uint8_t>(p & 0xFF);
  data[3] = static_cast<std::uint8_t>(v >> 4);
  data[4] = static_cast<std::uint8_t>(((v & 0xF) << 4) | (t >> 8));
  data[5] = static_cast<std::uint8_t>(t & 0xFF);
  data[6] = byte(reply.temperature);
  if (family == MotorFamily::kDamiao) {
    data[0] = static_cast<std::uint8_t>((reply.id & 0x0F) | ((reply.status & 0x0F) << 4));
    data[7] = byte(reply.rotor_temperature);
  } else {
    data[0] = reply.id;
    data[7] = reply.status;
  }
  return data;
}

bool isFaultStatus(MotorFamily family, std::uint8_t status) noexcept {
  if (family == MotorFamily::kDamiao) return status != kDamiaoDisabled && status != kDamiaoEnabled;
  return status != 0;
}

const char* statusText(MotorFamily family, std::uint8_t status) noexcept {
  if (family == MotorFamily::kDamiao) {
    switch (status) {
      case 0x0:
        return "disabled";
      case 0x1:
        return "enabled";
      case 0x8:
        return "over-voltage";
      case 0x9:
        return "under-voltage";
      case 0xA:
        return "over-current";
      case 0xB:
        return "MOS over-temperature";
      case 0xC:
        return "coil over-temperature";
      case 0xD:
        return "communication lost";
      case 0xE:
        return "overload";
      default:
        return "unknown state code";
    }
  }
  // CubeMars AK series driver manual, MIT mode reply byte 7.
  switch (status) {
    case 0:
      return "no fault";
    case 1:
      return "motor over-temperature";
    case 2:
      return "over-current";
    case 3:
      return "over-voltage";
    case 4:
      return "under-voltage";
    case 5:
      return "encoder fault";
    case 6:
      return "MOSFET over-temperature";
    case 7:
      return "motor stall";
    default:
      return "unknown error code";
  }
}

}  // namespace crisp::can
