#include "crisp/log/log_schema.hpp"

namespace crisp {

std::string logColumnName(LogField field, int joint) {
  const LogColumn& column = logColumn(field);
  std::string name(column.name);
  if (column.per_joint) name += std::to_string(joint + 1);
  return name;
}

std::vector<std::string> logColumnNames(int dof, bool gripper) {
  std::vector<std::string> names;
  for (const LogColumn& column : kLogColumns) {
    if (column.gripper_only && !gripper) continue;
    const int count = column.per_joint ? dof : 1;
    for (int j = 0; j < count; ++j) names.push_back(logColumnName(column.field, j));
  }
  return names;
}

int logColumnIndex(LogField field, int joint, int dof) noexcept {
  int index = 0;
  for (const LogColumn& column : kLogColumns) {
    if (column.field == field) return index + (column.per_joint ? joint : 0);
    index += column.per_joint ? dof : 1;
  }
  return -1;
}

int findColumn(const std::vector<std::string>& header, std::string_view name) noexcept {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

}  // namespace crisp
