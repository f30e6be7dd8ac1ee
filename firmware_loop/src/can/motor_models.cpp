#include "crisp/can/motor_models.hpp"

#include <array>
#include <cctype>

namespace crisp::can {
namespace {

constexpr MitLimits limits(double p_max, double v_max, double t_max) {
  return {p_max, v_max, t_max, 500.0, 5.0};
}

// P_MAX rad / V_MAX rad/s / T_MAX Nm, from reference/can-protocols.md.
constexpr std::array kModels = {
    MotorModel{"AK10-9", MotorFamily::kCubeMars, limits(12.5, 50, 65)},
    MotorModel{"AK60-6", MotorFamily::kCubeMars, limits(12.5, 45, 15)},
    MotorModel{"AK70-10", MotorFamily::kCubeMars, limits(12.5, 50, 25)},
    MotorModel{"AK80-6", MotorFamily::kCubeMars, limits(12.5, 76, 12)},
    MotorModel{"AK80-9", MotorFamily::kCubeMars, limits(12.5, 50, 18)},
    MotorModel{"AK80-64", MotorFamily::kCubeMars, limits(12.5, 8, 144)},
    MotorModel{"DM3507", MotorFamily::kDamiao, limits(12.5, 50, 5)},
    MotorModel{"DM4310", MotorFamily::kDamiao, limits(12.5, 30, 10)},
    MotorModel{"DM4340", MotorFamily::kDamiao, limits(12.5, 10, 28)},
    MotorModel{"DM6006", MotorFamily::kDamiao, limits(12.5, 45, 20)},
    MotorModel{"DM8006", MotorFamily::kDamiao, limits(12.5, 45, 40)},
    MotorModel{"DM8009", MotorFamily::kDamiao, limits(12.5, 45, 54)},
    MotorModel{"DM10010", MotorFamily::kDamiao, limits(12.5, 20, 200)},
};

bool equalIgnoringCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::toupper(static_cast<unsigned char>(a[i])) !=
        std::toupper(static_cast<unsigned char>(b[i])))
      return false;
  }
  return true;
}

}  // namespace

std::span<const MotorModel> motorModels() { return kModels; }

const MotorModel* findMotorModel(std::string_view name) {
  for (const MotorModel& model : kModels) {
    if (equalIgnoringCase(model.name, name)) return &model;
  }
  return nullptr;
}

std::string motorModelNames() {
  std::string names;
  for (const MotorModel& model : kModels)
    names += (names.empty() ? "" : ", ") + std::string(model.name);
  return names;
}

const char* familyName(MotorFamily family) {
  return family == MotorFamily::kDamiao ? "Damiao" : "CubeMars AK";
}

}  // namespace crisp::can
