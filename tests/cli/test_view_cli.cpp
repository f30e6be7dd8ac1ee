// The live view through the crisp binary, without a browser (a WebSocket client plays the
// page): --view-control's requests validated as every run-time change (a bad stiffness refused
// with its reason, a good one applied, as the summary shows), a page of another site refused,
// crisp teleop --view showing the follower, crisp view FILE sending a log's rows as replay
// frames, and a bad file's errors naming the file and the line, column or dataset.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "child_process.hpp"
#include "crisp/log/log_schema.hpp"
#include "record_test_support.hpp"
#include "websocket_client.hpp"

namespace crisp {
namespace {

using nlohmann::json;

std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A crisp command running in the background, its stderr in a file: the port its view printed.
struct Background {
  std::filesystem::path err;
  std::unique_ptr<cli::ChildProcess> process;

  Background(const std::vector<std::string>& args, const std::string& name)
      : err(std::filesystem::temp_directory_path() /
            ("crisp_view_" + name + "_" + std::to_string(getpid()) + ".err")) {
    std::vector<std::string> argv = {CRISP_BINARY};
    argv.insert(argv.end(), args.begin(), args.end());
    process = std::make_unique<cli::ChildProcess>(argv, err.string());
  }
  ~Background() { std::filesystem::remove(err); }

  int port() {
    const std::regex url(R"(at http://127\.0\.0\.1:(\d+)/)");
    for (int i = 0; i < 600; ++i) {
      std::smatch match;
      const std::string text = readFile(err);
      if (std::regex_search(text, match, url)) return std::stoi(match[1]);
      if (!process->running()) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    ADD_FAILURE() << "no view URL printed: " << readFile(err);
    return 0;
  }
};

std::string origin(int port) { return "http://127.0.0.1:" + std::to_string(port); }

// The next message of `type` (others passed over).
json next(test::WebSocketClient& page, const std::string& type) {
  for (int i = 0; i < 1000; ++i) {
    const auto message = page.receive(10000);
    if (!message) return nullptr;
    json m = json::parse(*message);
    if (m["type"] == type) return m;
  }
  return nullptr;
}

TEST(ViewCli, ControlRequestsAreValidatedAsEveryRunTimeChangeAndOtherSitesRefused) {
  Background run({"run", "--robot", "fr3", "--duration", "60", "--view", "127.0.0.1:0",
                  "--view-control", "--json"},
                 "control");
  const int port = run.port();
  ASSERT_GT(port, 0);
  {
    test::WebSocketClient evil(port);
    EXPECT_EQ(evil.handshake("http://evil.example").find(" 101 "), std::string::npos);
  }
  test::WebSocketClient page(port);
  ASSERT_NE(page.handshake(origin(port)).find(" 101 "), std::string::npos);
  const json scene = next(page, "scene");
  ASSERT_FALSE(scene.is_null());
  EXPECT_TRUE(scene["control"].get<bool>());

  ASSERT_TRUE(page.sendText(R"({"type":"control","parameters":{"task.k_pos_x":-100}})"));
  const json refused = next(page, "reply");
  ASSERT_FALSE(refused.is_null());
  EXPECT_FALSE(refused["ok"].get<bool>());
  const std::string reason = refused["error"];
  EXPECT_NE(reason.find("task.k_pos_x = -100 must not be negative"), std::string::npos) << reason;

  ASSERT_TRUE(page.sendText(
      R"({"type":"control","parameters":{"task.k_pos_x":900,"task.k_pos_y":900,"task.k_pos_z":900}})"));
  const json applied = next(page, "reply");
  ASSERT_FALSE(applied.is_null());
  EXPECT_TRUE(applied["ok"].get<bool>()) << applied.dump();
  ASSERT_TRUE(page.sendText(R"({"type":"control","stop":true})"));
  EXPECT_TRUE(next(page, "reply")["ok"].get<bool>());
  EXPECT_FALSE(next(page, "end").is_null());
  ASSERT_EQ(run.process->wait(), 0) << readFile(run.err);
  const json summary = json::parse(run.process->out());
  EXPECT_EQ(summary["stopped_by"], "view");
  EXPECT_EQ(summary["parameter_changes"], 1);
  EXPECT_EQ(summary["parameter_changes_refused"], 1);
  ASSERT_EQ(summary["parameter_refusals"].size(), 1u);
  EXPECT_EQ(summary["parameter_refusals"][0], "view: " + reason);
  EXPECT_EQ(summary["view"]["control_applied"], 2);  // the stiffness and the stop
  EXPECT_EQ(summary["view"]["control_refused"], 1);
  EXPECT_EQ(summary["view"]["refused"], 1);  // the other site's page
  EXPECT_LT(summary["duration_s"].get<double>(), 60.0);
}

TEST(ViewCli, TeleopShowsTheFollowerTrackingTheLeadersTarget) {
  Background teleop(
      {"teleop", "fr3:sim", "panda:sim", "--duration", "3", "--view", "127.0.0.1:0", "--json"},
      "teleop");
  const int port = teleop.port();
  ASSERT_GT(port, 0);
  test::WebSocketClient page(port);
  ASSERT_NE(page.handshake(origin(port)).find(" 101 "), std::string::npos);
  const json scene = next(page, "scene");
  ASSERT_FALSE(scene.is_null());
  EXPECT_EQ(scene["robot"], "panda");  // the follower drawn
  EXPECT_EQ(scene["teleop"]["leader"], "fr3:sim");
  EXPECT_EQ(scene["teleop"]["follower"], "panda:sim");
  EXPECT_FALSE(scene["geometry"].is_null());
  // The operator's circle moves the leader, so the follower's target (the leader's) moves.
  std::vector<double> first, last;
  int states = 0;
  while (const auto message = page.receive(10000)) {
    const json m = json::parse(*message);
    if (m["type"] == "end") break;
    if (m["type"] != "state") continue;
    ++states;
    const std::vector<double> target = m["target"];
    if (first.empty()) first = target;
    last = target;
  }
  ASSERT_EQ(teleop.process->wait(), 0) << readFile(teleop.err);
  const json summary = json::parse(teleop.process->out());
  EXPECT_GE(states, 30);
  EXPECT_EQ(summary["view"]["sent"].get<int>(), states);
  ASSERT_EQ(first.size(), 7u);
  const double moved = std::hypot(last[0] - first[0], last[1] - first[1], last[2] - first[2]);
  EXPECT_GT(moved, 0.01) << "the leader's target did not move";
}

// The simulator's contacts on the page: the cube on the table from the start, the fingers on
// the cube while it is held (with the grasp's force, tens of N, not the cube's weight). In real
// time (11.5 s): --fast would be over in half a second, a dozen frames.
TEST(ViewCli, ContactForcesOfTheFingersOnTheCubeAndTheCubeOnTheTable) {
  Background run({"run", "--robot", "fr3", "--scene", "table-cube", "--demo", "pick-and-place",
                  "--view", "127.0.0.1:0", "--json"},
                 "contacts");
  const int port = run.port();
  ASSERT_GT(port, 0);
  test::WebSocketClient page(port);
  ASSERT_NE(page.handshake(origin(port)).find(" 101 "), std::string::npos);
  const json scene = next(page, "scene");
  ASSERT_FALSE(scene.is_null());
  const json& bodies = scene["geometry"]["bodies"];
  const auto name = [&](const json& contact) {
    return bodies.at(contact[6].get<std::size_t>())["name"].get<std::string>() + "|" +
           bodies.at(contact[7].get<std::size_t>())["name"].get<std::string>();
  };
  int states = 0, resting = 0, held = 0;
  double largest_grip = 0.0;
  while (const auto message = page.receive(20000)) {
    const json m = json::parse(*message);
    if (m["type"] == "end") break;
    if (m["type"] != "state" || !m.contains("contacts")) continue;
    ++states;
    const bool holding = m["grasp"] == "held";
    for (const json& c : m["contacts"]) {
      const std::string pair = name(c);
      const double newtons = std::hypot(c[3].get<double>(), c[4].get<double>(), c[5].get<double>());
      if (pair == "crisp_cube|world" && c[5].get<double>() > 0.0) ++resting;  // pushed up
      if (holding && pair.rfind("crisp_cube|", 0) == 0 && pair.find("finger") != std::string::npos)
        largest_grip = std::max(largest_grip, newtons), ++held;
    }
  }
  ASSERT_EQ(run.process->wait(), 0) << readFile(run.err);
  EXPECT_GE(states, 100);
  EXPECT_GT(resting, 0) << "no contact of the cube on the table pushing it up";
  EXPECT_GT(held, 0) << "no finger on the cube while it was held";
  EXPECT_GT(largest_grip, 1.0) << "N";
}

// The run's cameras (--camera, here those of the recording) on the page: binary messages of
// each camera's RGB image as the scene describes it, of the state at their time, a few a
// second beside the states.
TEST(ViewCli, TheRunsCamerasImagesReachThePageBesideTheStates) {
  const auto dir = test::freshDirectory("view_cameras");
  Background run(
      {"run",         "--robot",    "fr3",   "--scene",           "table-cube", "--demo",
       "step",        "--duration", "4",     "--record-episodes", dir.string(), "--episode-length",
       "4",           "--camera",   "wrist", "--camera",          "front",      "--view",
       "127.0.0.1:0", "--json"},
      "cameras");
  const int port = run.port();
  ASSERT_GT(port, 0);
  test::WebSocketClient page(port);
  ASSERT_NE(page.handshake(origin(port)).find(" 101 "), std::string::npos);
  const json scene = next(page, "scene");
  ASSERT_FALSE(scene.is_null());
  ASSERT_EQ(scene["cameras"].size(), 2u);
  EXPECT_EQ(scene["cameras"][1]["name"], "front");
  const int width = scene["cameras"][1]["width"], height = scene["cameras"][1]["height"];
  EXPECT_EQ(width, 224);  // the preset's size (at most 320 wide for the view)
  int states = 0, images = 0, front = 0;
  double last_t = -1.0;
  std::size_t front_colours = 0;
  while (const auto message = page.receive(20000)) {
    if (!message->empty() && message->front() == '{') {
      const json m = json::parse(*message);
      if (m["type"] == "end") break;
      if (m["type"] == "state") ++states;
      continue;
    }
    ASSERT_GE(message->size(), 4u);
    const auto length = static_cast<std::size_t>(static_cast<unsigned char>((*message)[0])) |
                        static_cast<std::size_t>(static_cast<unsigned char>((*message)[1])) << 8;
    const json header = json::parse(message->substr(4, length));
    ++images;
    if (header["name"] != "front") continue;
    ++front;
    EXPECT_EQ(header["width"], width);
    EXPECT_EQ(header["height"], height);
    ASSERT_EQ(message->size(), 4 + length + static_cast<std::size_t>(3 * width * height));
    EXPECT_GT(header["t"].get<double>(), last_t);
    last_t = header["t"];
    std::set<std::string> colours;
    for (std::size_t p = 4 + length; p + 3 <= message->size(); p += 3 * 97)
      colours.insert(message->substr(p, 3));
    front_colours = std::max(front_colours, colours.size());
  }
  ASSERT_EQ(run.process->wait(), 0) << readFile(run.err);
  const json summary = json::parse(run.process->out());
  std::cout << "states " << states << ", images " << images << " (front " << front << "), view "
            << summary["view"].dump() << "\n";
  EXPECT_GE(states, 60);  // 4 s at 30 Hz, a loaded machine's page reader aside
  EXPECT_GE(front, 5);    // 4 s at 5 a second
  EXPECT_EQ(summary["view"]["images_sent"].get<int>(), images);
  EXPECT_GT(front_colours, 20u) << "the front camera's image is blank";
}

std::filesystem::path makeLog(const std::filesystem::path& dir) {
  const std::filesystem::path log = dir / "run.csv";
  const test::CommandResult run = test::runShell(std::string(CRISP_BINARY) +
                                                 " run --robot fr3 --demo step --duration 2 "
                                                 "--fast --log " +
                                                 log.string() + " > /dev/null 2>&1");
  EXPECT_EQ(run.exit_code, 0);
  return log;
}

TEST(ViewCli, AReplayIsTheSceneThenTheLogsRowsAtThirtyHertz) {
  const auto dir = test::freshDirectory("view_replay");
  const std::filesystem::path log = makeLog(dir);
  std::vector<std::string> rows;
  {
    std::ifstream in(log);
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) rows.push_back(line);
  }
  ASSERT_EQ(rows.size(), 2000u);
  Background view({"view", log.string()}, "replay");
  const int port = view.port();
  ASSERT_GT(port, 0);
  test::WebSocketClient page(port);
  ASSERT_NE(page.handshake(origin(port)).find(" 101 "), std::string::npos);
  const json scene = next(page, "scene");
  ASSERT_FALSE(scene.is_null());
  EXPECT_EQ(scene["replay"]["kind"], "log");
  EXPECT_EQ(scene["replay"]["rows"], 2000);
  std::vector<json> frames;
  while (true) {
    const json batch = next(page, "replay");
    ASSERT_FALSE(batch.is_null());
    EXPECT_EQ(batch["first"].get<std::size_t>(), frames.size());
    for (const json& f : batch["frames"]) frames.push_back(f);
    if (batch["last"].get<bool>()) break;
  }
  // 2 s at 30 Hz and the last row: ticks 0, 33 or 34, ... 1999.
  EXPECT_EQ(frames.size(), 61u);
  EXPECT_EQ(frames.size(), scene["replay"]["frames"].get<std::size_t>());
  EXPECT_EQ(frames.front()["tick"], 0);
  EXPECT_EQ(frames.back()["tick"], 1999);
  EXPECT_EQ(frames.back()["ticks"], 2000);
  for (std::size_t i = 1; i + 1 < frames.size(); ++i) {
    const double dt = frames[i]["t"].get<double>() - frames[i - 1]["t"].get<double>();
    EXPECT_NEAR(dt, 1.0 / 30.0, 0.0011) << i;
  }
  // A frame is its row: the log's position error at that tick.
  const std::size_t tick = frames[30]["tick"];
  const int column = logColumnIndex(LogField::kPositionError, 0, 7);
  std::stringstream row(rows[tick]);
  std::string field;
  for (int i = 0; i <= column; ++i) std::getline(row, field, ',');
  EXPECT_NEAR(frames[30]["position_error"].get<double>(), std::stod(field), 1e-6);
  view.process->signal(SIGINT);
  EXPECT_EQ(view.process->wait(), 0);
}

struct Outcome {
  int exit_code;
  std::string err;
};

Outcome crispView(const std::string& args) {
  const std::filesystem::path err =
      std::filesystem::temp_directory_path() / ("crisp_view_err_" + std::to_string(getpid()));
  const test::CommandResult run =
      test::runShell(std::string(CRISP_BINARY) + " view " + args + " 2>" + err.string());
  Outcome outcome{run.exit_code, readFile(err)};
  std::filesystem::remove(err);
  return outcome;
}

TEST(ViewCli, ABadFileIsAnErrorNamingTheFileAndTheLineColumnOrDataset) {
  const auto dir = test::freshDirectory("view_bad");
  const std::filesystem::path log = makeLog(dir);
  const std::string text = readFile(log);
  const std::string header = text.substr(0, text.find('\n'));
  std::vector<std::string> lines;
  std::stringstream all(text);
  for (std::string line; std::getline(all, line);) lines.push_back(line);

  const auto write = [&](const std::string& name, const std::string& content) {
    std::ofstream(dir / name) << content;
    return (dir / name).string();
  };
  Outcome o = crispView(write("other.csv", "time,x,y\n0,1,2\n"));
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.err.find("other.csv:1: not a crisp log"), std::string::npos) << o.err;

  std::string bad_row = lines[2];
  const std::size_t q2 = bad_row.find(',', bad_row.find(',') + 1);  // after t and q1
  bad_row.replace(q2 + 1, bad_row.find(',', q2 + 1) - q2 - 1, "abc");
  o = crispView(write("field.csv", header + "\n" + lines[1] + "\n" + bad_row + "\n"));
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.err.find("field.csv:3: column q2: 'abc' is not a number"), std::string::npos)
      << o.err;

  o = crispView(write("short.csv", header + "\n" + lines[1].substr(0, 40) + "\n"));
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.err.find("short.csv:2:"), std::string::npos) << o.err;
  // 55 columns of a seven-joint arm and the four of the FR3's hand.
  EXPECT_NE(o.err.find("fields, the header has 59 columns"), std::string::npos) << o.err;

  std::string renamed = header;
  renamed.replace(renamed.find("tau_cmd3"), 8, "torque_3");
  o = crispView(write("renamed.csv", renamed + "\n" + lines[1] + "\n"));
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.err.find("renamed.csv:1: column 25 is 'torque_3'"), std::string::npos) << o.err;

  // Six joints: not the robot's seven.
  std::string six;
  for (const std::string& name : logColumnNames(6)) six += (six.empty() ? "" : ",") + name;
  std::string zeros;
  for (std::size_t i = 0; i < logColumnNames(6).size(); ++i) zeros += i == 0 ? "0" : ",0";
  o = crispView(write("six.csv", six + "\n" + zeros + "\n"));
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.err.find("six.csv has 6 joints, robot fr3 has 7"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("--robot"), std::string::npos) << o.err;

  // An episode file: a demo it does not have; a file cut short.
  const test::CommandResult record =
      test::runShell(std::string(CRISP_BINARY) +
                     " record --robot fr3 --fast --duration 1 --episode-length 1 --out " +
                     (dir / "episodes").string() + " > /dev/null 2>&1");
  ASSERT_EQ(record.exit_code, 0);
  std::string episode;
  for (const auto& entry : std::filesystem::directory_iterator(dir / "episodes"))
    episode = entry.path().string();
  o = crispView(episode + " --demo demo_4");
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.err.find(episode + ": no demo 'demo_4' in /data (it has demo_0)"), std::string::npos)
      << o.err;
  const std::string bytes = readFile(episode);
  o = crispView(write("cut.hdf5", bytes.substr(0, 3000)));
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.err.find("cut.hdf5: "), std::string::npos) << o.err;
  o = crispView(log.string() + " --demo demo_0");
  EXPECT_NE(o.err.find("--demo: " + log.string() + " is a log, not an episode file"),
            std::string::npos)
      << o.err;
}

}  // namespace
}  // namespace crisp
