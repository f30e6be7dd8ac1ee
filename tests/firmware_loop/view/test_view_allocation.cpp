// The live view adds nothing to the heap on the loop thread: an FR3 loop on the MuJoCo plant
// in real time while the view's server samples its state for three pages that read every
// frame, with the plant's contacts (the cube on the table) stored for the view every tenth
// tick. Every malloc and operator new on the loop thread between its first and last tick is
// counted.
#include <gtest/gtest.h>

#include <atomic>
#include <nlohmann/json.hpp>
#include <thread>

#include "allocation_counter.hpp"

#include "crisp/control/controller.hpp"
#include "crisp/loop/control_loop.hpp"
#include "crisp/presets/presets.hpp"
#include "crisp/sim/mujoco_plant.hpp"
#include "crisp/view/view_server.hpp"
#include "loop_test_support.hpp"
#include "websocket_client.hpp"

namespace crisp::view {
namespace {

TEST(ViewAllocation, ThreePagesReadingAllocateNothingOnTheLoopThread) {
  const Model model = test::loadFr3();
  const control::ControllerParameters parameters =
      presets::loadRobotPreset(std::string(CRISP_DATA_DIR) + "/robots/fr3", "cartesian_impedance",
                               model)
          .parameters;
  control::Controller controller;
  controller.configure(model, parameters);
  sim::PlantOptions options;
  options.firmware_gravity_compensation = true;
  options.home = test::fr3Home();
  options.scene = "table-cube";
  sim::MujocoPlant plant(test::robotFile("fr3", ".xml"), model, options);
  loop::BackendState initial;
  initial.q = test::fr3Home();
  initial.qd = VectorX::Zero(7);
  plant.configure(initial);
  plant.enableContactSnapshots();

  loop::ControllerLaw law(controller);
  loop::LoopConfig config;
  config.max_ticks = 1000;  // 1 s in real time
  config.on_ticks_begin = crisp::test::beginCountingOnThisThread;
  config.on_ticks_end = crisp::test::endCountingOnThisThread;
  loop::ControlLoop loop(model, plant, law, config);

  ViewConfig view;
  view.address = parseViewAddress("127.0.0.1:0");
  view.frame_rate_hz = 60.0;
  view.page_dir = std::string(CRISP_DATA_DIR) + "/view";
  view.three_dir = CRISP_THREE_JS_DIR;
  view.scene_json = R"({"type":"scene"})";
  std::atomic<int> contacts_seen{0};
  view.frame_extra = [&plant, &contacts_seen](std::string& fields) {
    sim::PlantContacts contacts;
    if (plant.latestContacts(contacts) > 0 && contacts.count > 0) ++contacts_seen;
    fields += ",\"contacts\":" + std::to_string(contacts.count);
  };
  ViewServer server([&loop](loop::TickRecord& r) { return loop.latestState(r); }, view);
  server.start();

  const std::string origin = "http://127.0.0.1:" + std::to_string(server.port());
  std::atomic<int> states[3] = {0, 0, 0};
  std::vector<std::thread> pages;
  std::atomic<int> refused{0};
  for (int i = 0; i < 3; ++i)
    pages.emplace_back([&, i] {
      test::WebSocketClient page(server.port());
      if (page.handshake(origin).find(" 101 ") == std::string::npos) {
        ++refused;
        return;
      }
      while (const auto message = page.receive())
        if (nlohmann::json::parse(*message)["type"] == "state") ++states[i];
    });
  while (server.statistics().pages < 3 && refused == 0) std::this_thread::yield();
  ASSERT_EQ(refused, 0);

  const long before = crisp::test::countedAllocations();
  loop.start();
  loop.join();
  const long during = crisp::test::countedAllocations() - before;
  server.stop();
  for (std::thread& page : pages) page.join();

  EXPECT_EQ(during, 0);
  EXPECT_EQ(loop.statistics().ticks, 1000u);
  for (int i = 0; i < 3; ++i) EXPECT_GE(states[i].load(), 10) << "page " << i;
  EXPECT_GE(server.statistics().sent, 30u);
  EXPECT_GE(contacts_seen.load(), 10) << "frames with the cube's contacts";
}

}  // namespace
}  // namespace crisp::view
