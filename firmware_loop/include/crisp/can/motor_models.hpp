#pragma once
// The MIT-protocol actuators crisp knows: value ranges of the command and reply fields
// (factory firmware settings; a motor flashed with other ranges needs per-joint overrides)
// and which reply layout the family uses.
#include <span>
#include <string>
#include <string_view>

namespace crisp::can {

enum class MotorFamily {
  kCubeMars,  // T-Motor/CubeMars AK: reply byte 0 = motor id, byte 7 = error code
  kDamiao,    // Damiao DM: reply byte 0 = id | state << 4, byte 7 = rotor temperature
};

// Symmetric ranges: position in [-p_max, p_max] (rad), velocity (rad/s), torque (Nm) alike;
// gains kp in [0, kp_max] (Nm/rad), kd in [0, kd_max] (Nm s/rad). All at the motor's output.
struct MitLimits {
  double p_max = 12.5;
  double v_max = 0.0;
  double t_max = 0.0;
  double kp_max = 500.0;
  double kd_max = 5.0;
};

struct MotorModel {
  const char* name;
  MotorFamily family;
  MitLimits limits;
};

// The table, in the order of reference/can-protocols.md.
std::span<const MotorModel> motorModels();
// Case-insensitive; nullptr when unknown.
const MotorModel* findMotorModel(std::string_view name);
// "AK10-9, AK60-6, ..." for error messages.
std::string motorModelNames();
const char* familyName(MotorFamily family);

}  // namespace crisp::can
