// The log CSV's one column table (crisp/log/log_schema.hpp) and the loop's writer: the
// header is the architecture's layout, a column's index is where its name is, and every
// value of a row lands in the column the table names for it.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <sstream>

#include "crisp/log/log_schema.hpp"
#include "crisp/loop/log_reader.hpp"
#include "crisp/loop/log_writer.hpp"
#include "temp_path.hpp"

namespace crisp {
namespace {

TEST(LogSchema, HeaderStartsWithTimeThenJointPositionsVelocitiesTorques) {
  const std::vector<std::string> names = logColumnNames(3);
  const std::vector<std::string> first = {"t",   "q1",  "q2",   "q3",   "qd1",
                                          "qd2", "qd3", "tau1", "tau2", "tau3"};
  ASSERT_GE(names.size(), first.size());
  EXPECT_EQ(std::vector<std::string>(names.begin(), names.begin() + first.size()), first);
  EXPECT_EQ(names[10], "tau_cmd1");
  EXPECT_EQ(names.back(), "compute_us");
  EXPECT_EQ(names.size(), 4u * 3 + 27);
}

// A robot with a gripper: the same header and four columns after it, in the order the
// schema documents; without one, none of them.
TEST(LogSchema, TheGrippersColumnsAreAddedAtTheEndOnlyForARobotWithAGripper) {
  const std::vector<std::string> arm = logColumnNames(7);
  const std::vector<std::string> hand = logColumnNames(7, true);
  ASSERT_EQ(hand.size(), arm.size() + 4);
  EXPECT_EQ(std::vector<std::string>(hand.begin(), hand.begin() + arm.size()), arm);
  EXPECT_EQ(std::vector<std::string>(hand.begin() + arm.size(), hand.end()),
            (std::vector<std::string>{"gripper_opening", "gripper_target", "gripper_force",
                                      "gripper_grasp"}));
  for (const std::string& name : arm) EXPECT_EQ(name.rfind("gripper", 0), std::string::npos);
  for (const char* name : {"gripper_opening", "gripper_target", "gripper_force", "gripper_grasp"})
    EXPECT_EQ(findColumn(arm, name), -1) << name;
}

TEST(LogSchema, IndexOfEveryColumnIsWhereItsNameIs) {
  for (int dof = 1; dof <= kMaxDof; ++dof) {
    const std::vector<std::string> names = logColumnNames(dof, true);
    EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size()) << dof;
    for (const LogColumn& column : kLogColumns) {
      for (int j = 0; j < (column.per_joint ? dof : 1); ++j) {
        const std::string name = logColumnName(column.field, j);
        const int index = logColumnIndex(column.field, j, dof);
        ASSERT_GE(index, 0) << name;
        ASSERT_LT(index, static_cast<int>(names.size())) << name;
        EXPECT_EQ(names[index], name) << dof;
        EXPECT_EQ(findColumn(names, name), index) << name;
      }
    }
  }
  EXPECT_EQ(findColumn(logColumnNames(7), "qd8"), -1);
}

// A record whose every field holds a value of its own, written as a row and read back
// by column name.
TEST(LogSchema, WriterPutsEveryValueInTheColumnNamedForIt) {
  constexpr int kDof = 7;
  loop::TickRecord r;
  r.tick = 4321;
  r.t = 4.321;
  r.flags = 0x10203u;
  for (int j = 0; j < kDof; ++j) {
    r.q[j] = 1.0 + j;
    r.qd[j] = 10.0 + j;
    r.tau[j] = 20.0 + j;
    r.tau_cmd[j] = 30.0 + j;
  }
  for (int k = 0; k < 3; ++k) r.target_position[k] = 40.0 + k, r.ee_position[k] = 50.0 + k;
  for (int k = 0; k < 4; ++k) r.target_quaternion[k] = 60.0 + k, r.ee_quaternion[k] = 70.0 + k;
  for (int k = 0; k < 6; ++k) r.pose_error[k] = 80.0 + k;
  r.position_error = 90.5;
  r.rotation_error = 91.5;
  r.wakeup_latency_us = 92.5;
  r.compute_us = 93.5;
  r.gripper_opening = 0.0375;
  r.gripper_target = 0.0125;
  r.gripper_force = 41.5;
  r.gripper_grasp = 3;
  std::string row;
  loop::appendLogRow(r, kDof, row, true);
  ASSERT_EQ(row.back(), '\n');
  row.pop_back();
  std::vector<std::string> fields;
  std::stringstream stream(row);
  for (std::string field; std::getline(stream, field, ',');) fields.push_back(field);
  const std::vector<std::string> names = logColumnNames(kDof, true);
  ASSERT_EQ(fields.size(), names.size());
  const auto value = [&](const char* name) { return fields[findColumn(names, name)]; };
  EXPECT_EQ(value("t"), "4.321");
  EXPECT_EQ(value("q3"), "3");
  EXPECT_EQ(value("qd1"), "10");
  EXPECT_EQ(value("tau7"), "26");
  EXPECT_EQ(value("tau_cmd2"), "31");
  EXPECT_EQ(value("target_z"), "42");
  EXPECT_EQ(value("target_qw"), "63");
  EXPECT_EQ(value("ee_x"), "50");
  EXPECT_EQ(value("ee_qy"), "71");
  EXPECT_EQ(value("e_x"), "80");
  EXPECT_EQ(value("e_rz"), "85");
  EXPECT_EQ(value("position_error"), "90.5");
  EXPECT_EQ(value("rotation_error"), "91.5");
  EXPECT_EQ(value("flags"), std::to_string(0x10203u));
  EXPECT_EQ(value("tick"), "4321");
  EXPECT_EQ(value("wakeup_latency_us"), "92.5");
  EXPECT_EQ(value("compute_us"), "93.5");
  EXPECT_EQ(value("gripper_opening"), "0.0375");
  EXPECT_EQ(value("gripper_target"), "0.0125");
  EXPECT_EQ(value("gripper_force"), "41.5");
  EXPECT_EQ(value("gripper_grasp"), "3");
  // Without a gripper the row ends at compute_us, whatever the record's gripper fields hold.
  std::string arm_row;
  loop::appendLogRow(r, kDof, arm_row);
  EXPECT_EQ(std::count(arm_row.begin(), arm_row.end(), ','),
            static_cast<std::ptrdiff_t>(logColumnNames(kDof).size()) - 1);
  EXPECT_EQ(arm_row.substr(arm_row.size() - 6), ",93.5\n");
}

// What the writer writes, the reader (crisp view FILE) reads back: a log with the gripper's
// columns and one without, each value in its field, the gripper flag kept only with them.
TEST(LogSchema, TheReaderTakesBackWhatTheWriterWroteWithAndWithoutAGripper) {
  for (const bool gripper : {false, true}) {
    const std::string path = test::tempPath(gripper ? "hand_log.csv" : "arm_log.csv");
    loop::SpscRing<loop::TickRecord> ring(8);
    std::vector<loop::TickRecord> written(3);
    {
      loop::LogWriter writer(path, 7, gripper, ring);
      for (int k = 0; k < 3; ++k) {
        loop::TickRecord& r = written[k];
        r.dof = 7;
        r.tick = 10 + k;
        r.t = 0.001 * r.tick;
        for (int j = 0; j < 7; ++j) r.q[j] = 0.1 * j + k;
        r.ee_position[2] = 0.5 + k;
        r.flags = loop::kLoopFlagGripper;
        r.gripper_opening = 0.04 - 0.01 * k;
        r.gripper_target = 0.02;
        r.gripper_force = 10.0 * k;
        r.gripper_grasp = static_cast<std::uint32_t>(k + 1);
        ASSERT_TRUE(ring.push(r));
      }
      writer.finish();
    }
    std::vector<loop::TickRecord> read;
    const loop::LogSummary summary =
        loop::readLog(path, [&](const loop::TickRecord& r) { read.push_back(r); });
    EXPECT_EQ(summary.dof, 7);
    EXPECT_EQ(summary.gripper, gripper);
    ASSERT_EQ(read.size(), 3u);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(read[k].tick, written[k].tick);
      EXPECT_DOUBLE_EQ(read[k].q[6], written[k].q[6]);
      EXPECT_DOUBLE_EQ(read[k].ee_position[2], written[k].ee_position[2]);
      EXPECT_EQ((read[k].flags & loop::kLoopFlagGripper) != 0, gripper);
      EXPECT_DOUBLE_EQ(read[k].gripper_opening, gripper ? written[k].gripper_opening : 0.0);
      EXPECT_DOUBLE_EQ(read[k].gripper_force, gripper ? written[k].gripper_force : 0.0);
      EXPECT_EQ(read[k].gripper_grasp, gripper ? written[k].gripper_grasp : 0u);
    }
    std::remove(path.c_str());
  }
}

}  // namespace
}  // namespace crisp
