// The log reader: what it keeps, what it drops, and how it says what is wrong.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

#include "crisp/identify/joint_log.hpp"
#include "synthetic_log.hpp"

namespace crisp {
namespace {

using identify::LogError;
using identify::LogReadOptions;
using identify::readJointLog;

// Appends ",<prefix><j>" piece by piece: "," + std::string(prefix) + ... trips GCC 12's
// memcpy false positives (-Wrestrict, -Wstringop-overflow: GCC bug 105329) at -O3.
void appendColumn(std::string& line, const char* prefix, int j) {
  line += ',';
  line += prefix;
  line += std::to_string(j);
}

std::string header(int n, const std::string& extra = "") {
  std::string h = "t";
  for (const char* prefix : {"q", "qd", "tau"})
    for (int j = 1; j <= n; ++j) appendColumn(h, prefix, j);
  return h + extra;
}

// Row i of a smooth 7-joint log: t = i ms, q_j = sin, qd_j = cos, tau_j = i + j.
std::string row(int i, int n = 7, double t_override = NAN) {
  const double t = std::isnan(t_override) ? 1e-3 * i : t_override;
  std::ostringstream out;
  out.precision(12);
  out << t;
  for (int j = 0; j < n; ++j) out << "," << std::sin(1e-3 * i + j);
  for (int j = 0; j < n; ++j) out << "," << std::cos(1e-3 * i + j);
  for (int j = 0; j < n; ++j) out << "," << i + 0.5 * j;
  return out.str();
}

class JointLogTest : public ::testing::Test {
 protected:
  // Writes header + rows 0..count-1 (each passed through edit) and returns the path.
  std::string write(const std::string& head, int count,
                    const std::function<std::string(int, const std::string&)>& edit = {}) {
    const std::string path = dir_.file("log.csv");
    std::ofstream file(path);
    file << head << "\n";
    for (int i = 0; i < count; ++i) {
      const std::string line = row(i);
      file << (edit ? edit(i, line) : line) << "\n";
    }
    return path;
  }
  LogReadOptions options(int dof = 7) {
    LogReadOptions o;
    o.dof = dof;
    o.robot_name = "fr3";
    return o;
  }
  // The LogError message of reading path (fails the test if it reads fine).
  std::string error(const std::string& path, const LogReadOptions& o) {
    try {
      readJointLog(path, o);
    } catch (const LogError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no error for " << path;
    return "";
  }
  test::TempDir dir_;
};

TEST_F(JointLogTest, KeepsEveryValueInItsColumn) {
  const identify::JointLog log =
      readJointLog(write(header(7, ",tau_cmd1,note"), 300,
                         [](int, const std::string& line) { return line + ",1.5,x"; }),
                   options());
  ASSERT_EQ(log.samples(), 300u);
  EXPECT_EQ(log.rows, 300u);
  EXPECT_EQ(log.repeats_dropped, 0u);
  EXPECT_DOUBLE_EQ(log.t[250], 0.25);
  EXPECT_NEAR(log.q()(3, 250), std::sin(0.25 + 3), 1e-11);
  EXPECT_NEAR(log.qd()(6, 250), std::cos(0.25 + 6), 1e-11);
  EXPECT_DOUBLE_EQ(log.tau()(2, 250), 251.0);
}

TEST_F(JointLogTest, ColumnsMayComeInAnyOrder) {
  // tau first, then t, then q and qd: found by name.
  std::string head = "";
  for (int j = 1; j <= 7; ++j) head += "tau" + std::to_string(j) + ",";
  head += "t";
  for (const char* prefix : {"q", "qd"})
    for (int j = 1; j <= 7; ++j) appendColumn(head, prefix, j);
  const std::string path = write(head, 250, [](int i, const std::string&) {
    std::ostringstream out;
    for (int j = 0; j < 7; ++j) out << i + 0.5 * j << ",";
    out << 1e-3 * i;
    for (int j = 0; j < 7; ++j) out << "," << 0.1 * j;
    for (int j = 0; j < 7; ++j) out << "," << -0.1 * j;
    return out.str();
  });
  const identify::JointLog log = readJointLog(path, options());
  EXPECT_DOUBLE_EQ(log.t[100], 0.1);
  EXPECT_DOUBLE_EQ(log.tau()(4, 100), 102.0);
  EXPECT_DOUBLE_EQ(log.q()(4, 100), 0.4);
  EXPECT_DOUBLE_EQ(log.qd()(4, 100), -0.4);
}

TEST_F(JointLogTest, DropsExactRepeatsWhateverTheirTimeStamp) {
  // Every tenth row is written again with a later time stamp (a stale sample), one of
  // them even with an earlier one: all dropped, no time error.
  const std::string path = dir_.file("repeats.csv");
  std::ofstream file(path);
  file << header(7) << "\n";
  for (int i = 0; i < 400; ++i) {
    file << row(i) << "\n";
    if (i % 10 == 0) file << row(i, 7, 1e-3 * i + 4e-4) << "\n";
    if (i == 55) file << row(i, 7, 0.0) << "\n";
  }
  file.close();
  const identify::JointLog log = readJointLog(path, options());
  EXPECT_EQ(log.rows, 441u);
  EXPECT_EQ(log.repeats_dropped, 41u);
  ASSERT_EQ(log.samples(), 400u);
  for (std::size_t i = 1; i < log.samples(); ++i) EXPECT_NEAR(log.t[i] - log.t[i - 1], 1e-3, 1e-12);
}

TEST_F(JointLogTest, MissingColumnIsNamed) {
  std::string head = header(7);
  head = head.substr(0, head.rfind(",tau7"));
  const std::string message = error(write(head, 250), options());
  EXPECT_NE(message.find("log.csv:1: missing column tau7;"), std::string::npos) << message;
  EXPECT_NE(message.find("t, q1..q7, qd1..qd7 and tau1..tau7"), std::string::npos) << message;
}

TEST_F(JointLogTest, MisnamedColumnsAreNamedWithTheLikelyIntent) {
  std::string head = header(7);
  head.replace(head.find("qd1"), 3, "dq1");
  head.replace(0, 1, "time");
  const std::string message = error(write(head, 250), options());
  EXPECT_NE(message.find("missing columns t (is 'time' meant?), qd1 (is 'dq1' meant?)"),
            std::string::npos)
      << message;
}

TEST_F(JointLogTest, JointCountMustMatchTheRobot) {
  const std::string path = dir_.file("six.csv");
  std::ofstream file(path);
  file << header(6) << "\n";
  for (int i = 0; i < 250; ++i) file << row(i, 6) << "\n";
  file.close();
  const std::string message = error(path, options());
  EXPECT_NE(message.find("six.csv:1: the log has 6 joints (q1..q6), robot 'fr3' has 7"),
            std::string::npos)
      << message;
}

TEST_F(JointLogTest, TooFewRowsIsAnError) {
  const std::string message = error(write(header(7), 50), options());
  EXPECT_NE(message.find("only 50 distinct samples"), std::string::npos) << message;
  EXPECT_NE(message.find("at least 200"), std::string::npos) << message;
}

TEST_F(JointLogTest, TimeGoingBackNamesTheLines) {
  const std::string path = write(header(7), 300, [](int i, const std::string& line) {
    return i == 120 ? row(i, 7, 0.05) : line;
  });
  const std::string message = error(path, options());
  // Row i is on line i + 2 (the header is line 1).
  EXPECT_NE(message.find("log.csv:122: time goes back: t = 0.05 after t = 0.119 on line 121"),
            std::string::npos)
      << message;
}

TEST_F(JointLogTest, NanNamesRowAndColumn) {
  const std::string path = write(header(7), 300, [](int i, const std::string& line) {
    if (i != 77) return line;
    std::string edited = line;
    std::size_t field = 0;
    for (int commas = 0; commas < 10; ++commas) field = edited.find(',', field) + 1;
    const std::size_t end = edited.find(',', field);
    return edited.replace(field, end - field, "nan");  // field 11: qd3
  });
  const std::string message = error(path, options());
  EXPECT_NE(message.find("log.csv:79: column 'qd3' (field 11) is NaN"), std::string::npos)
      << message;
}

TEST_F(JointLogTest, TextAndEmptyFieldsAndShortRowsAreNamed) {
  auto replaceField = [](const std::string& line, int index, const std::string& value) {
    std::string edited = line;
    std::size_t field = 0;
    for (int commas = 0; commas < index; ++commas) field = edited.find(',', field) + 1;
    const std::size_t end = edited.find(',', field);
    return edited.replace(field, end == std::string::npos ? std::string::npos : end - field, value);
  };
  std::string message = error(write(header(7), 300,
                                    [&](int i, const std::string& line) {
                                      return i == 5 ? replaceField(line, 0, "0.005s") : line;
                                    }),
                              options());
  EXPECT_NE(message.find("log.csv:7: column 't' (field 1): '0.005s' is not a number"),
            std::string::npos)
      << message;
  message = error(write(header(7), 300,
                        [&](int i, const std::string& line) {
                          return i == 6 ? replaceField(line, 21, " ") : line;
                        }),
                  options());
  EXPECT_NE(message.find("log.csv:8: column 'tau7' (field 22) is empty"), std::string::npos)
      << message;
  message = error(write(header(7), 300,
                        [&](int i, const std::string& line) {
                          return i == 9 ? line.substr(0, line.rfind(',')) : line;
                        }),
                  options());
  EXPECT_NE(message.find("log.csv:11: the row has only 21 fields; column 'tau7' is field 22"),
            std::string::npos)
      << message;
  message = error(write(header(7), 300,
                        [&](int i, const std::string& line) {
                          return i == 9 ? replaceField(line, 3, "inf") : line;
                        }),
                  options());
  EXPECT_NE(message.find("log.csv:11: column 'q3' (field 4) is infinite"), std::string::npos)
      << message;
}

TEST_F(JointLogTest, DuplicateColumnAndMissingFileAreErrors) {
  std::string message = error(write(header(7, ",q2"), 300), options());
  EXPECT_NE(message.find("column 'q2' appears twice (columns 3 and 23)"), std::string::npos)
      << message;
  message = error(dir_.file("absent.csv"), options());
  EXPECT_NE(message.find("cannot open log"), std::string::npos) << message;
}

TEST(ClosestColumn, SuggestsOnlyLikelyIntents) {
  EXPECT_EQ(identify::closestColumn("qd1", {"dq1", "x"}), "dq1");
  EXPECT_EQ(identify::closestColumn("q3", {"q_3", "tau"}), "q_3");
  EXPECT_EQ(identify::closestColumn("tau2", {"Tau2"}), "Tau2");
  EXPECT_EQ(identify::closestColumn("t", {"time"}), "time");
  EXPECT_EQ(identify::closestColumn("t", {"x", "qd"}), "");
  EXPECT_EQ(identify::closestColumn("tau7", {"velocity"}), "");
}

}  // namespace
}  // namespace crisp
