// The live view's server without a browser: the address option, which origins may open the
// WebSocket (the page's own, not another site's), what a page receives (the scene once, then
// states), read-only refusals, and a page that stops reading losing frames, not memory.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "crisp/sanitizer_build.hpp"
#include "crisp/view/origin_check.hpp"
#include "crisp/view/view_address.hpp"
#include "crisp/view/view_server.hpp"
#include "websocket_client.hpp"

#if CRISP_ADDRESS_SANITIZER || CRISP_THREAD_SANITIZER
// The sanitizers' allocator: the bytes the program's live blocks hold.
extern "C" std::size_t __sanitizer_get_current_allocated_bytes();
#endif

namespace crisp::view {
namespace {

using nlohmann::json;

TEST(ViewAddress, PortAloneIsLoopbackAndAddressesAreNumeric) {
  const ViewAddress a = parseViewAddress("8765");
  EXPECT_EQ(a.address, "127.0.0.1");
  EXPECT_EQ(a.port, 8765);
  EXPECT_TRUE(isLoopback(a));
  const ViewAddress b = parseViewAddress("0.0.0.0:80");
  EXPECT_TRUE(isWildcard(b));
  EXPECT_EQ(viewUrl(b, 80), "http://127.0.0.1:80/");
  const ViewAddress c = parseViewAddress("[::1]:9000");
  EXPECT_TRUE(c.ipv6);
  EXPECT_EQ(c.address, "::1");
  EXPECT_EQ(viewUrl(c, 9000), "http://[::1]:9000/");
  for (const char* bad : {"", "http", "65536", "-1", "1.2.3:80", "localhost:80", "[::1]80",
                          "127.0.0.1:", "99999999999"})
    EXPECT_THROW(parseViewAddress(bad), std::invalid_argument) << bad;
}

TEST(OriginCheck, ThePagesOwnOriginsPassAndOtherSitesDoNot) {
  const ViewAddress loopback = parseViewAddress("8765");
  EXPECT_TRUE(originAllowed(loopback, 8765, "http://127.0.0.1:8765", "127.0.0.1:8765"));
  EXPECT_TRUE(originAllowed(loopback, 8765, "http://localhost:8765", "localhost:8765"));
  EXPECT_TRUE(originAllowed(loopback, 8765, "HTTP://LOCALHOST:8765", "localhost:8765"));
  EXPECT_TRUE(originAllowed(loopback, 8765, "", ""));  // not a page: a program
  EXPECT_FALSE(originAllowed(loopback, 8765, "http://evil.example", "127.0.0.1:8765"));
  EXPECT_FALSE(originAllowed(loopback, 8765, "http://127.0.0.1:9999", "127.0.0.1:8765"));
  EXPECT_FALSE(originAllowed(loopback, 8765, "https://127.0.0.1:8765", "127.0.0.1:8765"));
  EXPECT_FALSE(originAllowed(loopback, 8765, "null", "127.0.0.1:8765"));  // a file:// page
  // DNS rebinding: another name resolved to 127.0.0.1 sends its own name as Host too.
  EXPECT_FALSE(originAllowed(loopback, 8765, "http://evil.example:8765", "evil.example:8765"));
  const ViewAddress every = parseViewAddress("0.0.0.0:8765");
  EXPECT_TRUE(originAllowed(every, 8765, "http://robot-pc:8765", "robot-pc:8765"));
  EXPECT_FALSE(originAllowed(every, 8765, "http://evil.example", "robot-pc:8765"));
}

// A stand-in for the loop's state mailbox: a new tick every time it is read.
struct CountingState {
  std::atomic<std::uint64_t> ticks{0};
  std::uint64_t operator()(loop::TickRecord& r) {
    const std::uint64_t n = ++ticks;
    r = loop::TickRecord{};
    r.tick = n - 1;
    r.t = static_cast<double>(n) * 0.001;
    r.dof = 7;
    r.position_error = 0.002;
    return n;
  }
};

ViewConfig testConfig(double frame_rate_hz = 60.0) {
  ViewConfig config;
  config.address = parseViewAddress("127.0.0.1:0");
  config.frame_rate_hz = frame_rate_hz;
  config.page_dir = std::string(CRISP_DATA_DIR) + "/view";
  config.three_dir = CRISP_THREE_JS_DIR;
  config.scene_json = R"({"type":"scene","robot":"test"})";
  return config;
}

std::string origin(const ViewServer& server) {
  return "http://127.0.0.1:" + std::to_string(server.port());
}

TEST(ViewServer, ThePageGetsTheSceneThenStatesOfIncreasingTicks) {
  auto state = std::make_shared<CountingState>();
  ViewServer server([state](loop::TickRecord& r) { return (*state)(r); }, testConfig());
  ASSERT_GT(server.port(), 0);
  EXPECT_EQ(server.url(), origin(server) + "/");
  server.start();
  test::WebSocketClient page(server.port());
  EXPECT_NE(page.handshake(origin(server)).find(" 101 "), std::string::npos);
  const auto scene = page.receive();
  ASSERT_TRUE(scene);
  EXPECT_EQ(json::parse(*scene)["robot"], "test");
  std::uint64_t previous = 0;
  for (int i = 0; i < 5; ++i) {
    const auto message = page.receive();
    ASSERT_TRUE(message);
    const json frame = json::parse(*message);
    EXPECT_EQ(frame["type"], "state");
    EXPECT_GT(frame["ticks"].get<std::uint64_t>(), previous);
    previous = frame["ticks"];
    EXPECT_EQ(frame["q"].size(), 7u);
    EXPECT_DOUBLE_EQ(frame["position_error"].get<double>(), 0.002);
  }
  server.stop();
  // After the last state, the end of the run; then the server closes.
  std::optional<std::string> last;
  while (const auto message = page.receive()) last = message;
  ASSERT_TRUE(last);
  EXPECT_EQ(json::parse(*last)["type"], "end");
}

TEST(ViewServer, AnotherSitesPageAndOtherPathsAreRefused) {
  auto state = std::make_shared<CountingState>();
  ViewServer server([state](loop::TickRecord& r) { return (*state)(r); }, testConfig());
  server.start();
  {
    test::WebSocketClient evil(server.port());
    EXPECT_EQ(evil.handshake("http://evil.example").find(" 101 "), std::string::npos);
    EXPECT_FALSE(evil.receive(1000));
  }
  {
    test::WebSocketClient rebound(server.port());
    EXPECT_EQ(
        rebound.handshake("http://evil.example:" + std::to_string(server.port())).find(" 101 "),
        std::string::npos);
  }
  {
    test::WebSocketClient elsewhere(server.port());
    EXPECT_EQ(elsewhere.handshake(origin(server), "/other").find(" 101 "), std::string::npos);
  }
  EXPECT_EQ(server.statistics().refused, 3u);
  test::WebSocketClient own(server.port());
  EXPECT_NE(own.handshake(origin(server)).find(" 101 "), std::string::npos);
  EXPECT_TRUE(own.receive());
}

TEST(ViewServer, ReadOnlyRefusesAPagesRequest) {
  auto state = std::make_shared<CountingState>();
  ViewServer server([state](loop::TickRecord& r) { return (*state)(r); }, testConfig());
  server.start();
  test::WebSocketClient page(server.port());
  ASSERT_NE(page.handshake(origin(server)).find(" 101 "), std::string::npos);
  ASSERT_TRUE(page.sendText(R"({"type":"control","stop":true})"));
  bool refused = false;
  for (int i = 0; i < 100 && !refused; ++i) {
    const auto message = page.receive();
    ASSERT_TRUE(message);
    const json m = json::parse(*message);
    if (m["type"] == "reply") {
      EXPECT_FALSE(m["ok"].get<bool>());
      EXPECT_NE(m["error"].get<std::string>().find("--view-control"), std::string::npos);
      refused = true;
    }
  }
  EXPECT_TRUE(refused);
  EXPECT_EQ(server.statistics().control_refused, 1u);
}

TEST(ViewServer, ControlMessagesGoToTheHandlerAndItsRefusalBack) {
  auto state = std::make_shared<CountingState>();
  ViewConfig config = testConfig();
  std::vector<std::string> seen;
  config.control = [&seen](const std::string& message) {
    seen.push_back(message);
    return seen.size() == 1 ? std::string() : std::string("stiffness beyond the hard limit");
  };
  ViewServer server([state](loop::TickRecord& r) { return (*state)(r); }, config);
  server.start();
  test::WebSocketClient page(server.port());
  ASSERT_NE(page.handshake(origin(server)).find(" 101 "), std::string::npos);
  std::vector<json> replies;
  ASSERT_TRUE(page.sendText(R"({"type":"control","a":1})"));
  while (replies.size() < 1)
    if (const json m = json::parse(page.receive().value()); m["type"] == "reply")
      replies.push_back(m);
  ASSERT_TRUE(page.sendText(R"({"type":"control","a":2})"));
  while (replies.size() < 2)
    if (const json m = json::parse(page.receive().value()); m["type"] == "reply")
      replies.push_back(m);
  server.stop();
  EXPECT_TRUE(replies[0]["ok"].get<bool>());
  EXPECT_FALSE(replies[1]["ok"].get<bool>());
  EXPECT_EQ(replies[1]["error"], "stiffness beyond the hard limit");
  EXPECT_EQ(seen, (std::vector<std::string>{R"({"type":"control","a":1})",
                                            R"({"type":"control","a":2})"}));
}

// The memory the process holds, in kB: its resident pages; under a sanitizer its live heap
// instead, since freed blocks wait in the sanitizer's quarantine (resident, not reused) and
// every frame's text then added to the resident pages as if the server had kept it.
long residentKb() {
#if CRISP_ADDRESS_SANITIZER || CRISP_THREAD_SANITIZER
  return static_cast<long>(__sanitizer_get_current_allocated_bytes() / 1024);
#else
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
#endif
}

// A page that stops reading: its socket fills, then it gets no more frames (skipped), the
// other page keeps getting every frame, and the server's memory does not grow with the
// frames the stopped page misses.
TEST(ViewServer, APageThatStopsReadingLosesFramesNotMemory) {
  auto state = std::make_shared<CountingState>();
  ViewConfig config = testConfig(1000.0);
  config.scene_json = R"({"type":"scene","pad":")" + std::string(200000, 'x') + "\"}";
  ViewServer server([state](loop::TickRecord& r) { return (*state)(r); }, config);
  server.start();
  test::WebSocketClient stuck(server.port(), 4096);
  ASSERT_NE(stuck.handshake(origin(server)).find(" 101 "), std::string::npos);
  test::WebSocketClient reading(server.port());
  ASSERT_NE(reading.handshake(origin(server)).find(" 101 "), std::string::npos);
  const auto readFrames = [&](int count) {
    for (int i = 0; i < count; ++i) ASSERT_TRUE(reading.receive());
  };
  readFrames(300);  // the stuck page's socket is full by now (its scene alone fills it)
  const long rss_before = residentKb();
  const ViewStatistics before = server.statistics();
  readFrames(1500);
  const ViewStatistics after = server.statistics();
  const long rss_after = residentKb();
  // Every new frame reached the reading page, none the stuck one. (Some of the 1500 read were
  // sampled before `before`: in flight in the sockets, up to 64 kB of them.)
  EXPECT_GE(after.frames - before.frames, 1400u);
  EXPECT_GE(after.skipped, before.skipped + 1000u);
  EXPECT_EQ(after.pages, 2);
  // 1500 frames of about 600 bytes queued would be 900 kB: nothing like it grew.
  EXPECT_LT(rss_after - rss_before, 400) << "kB";
}

// Camera images (150 kB each, a new one every frame) to a page that stops reading: it keeps
// at most the one message in flight, the reading page gets the images, and the memory does
// not grow with the images the stopped page misses (200 of them would be 30 MB).
TEST(ViewServer, APageThatStopsReadingGetsNoQueueOfImages) {
  auto state = std::make_shared<CountingState>();
  ViewConfig config = testConfig(200.0);
  constexpr std::size_t kImageBytes = 150000;
  std::uint64_t made = 0;  // the view's thread's
  config.images = [&made](ViewImages& newest) {
    newest.number = ++made;
    newest.messages.assign(1, std::string(kImageBytes, static_cast<char>(made)));
    return true;
  };
  ViewServer server([state](loop::TickRecord& r) { return (*state)(r); }, config);
  server.start();
  test::WebSocketClient stuck(server.port(), 4096);
  ASSERT_NE(stuck.handshake(origin(server)).find(" 101 "), std::string::npos);
  test::WebSocketClient reading(server.port());
  ASSERT_NE(reading.handshake(origin(server)).find(" 101 "), std::string::npos);
  int images = 0;
  const auto read = [&](int count) {
    for (int i = 0; i < count; ++i) {
      const auto message = reading.receive();
      ASSERT_TRUE(message);
      if (message->size() == kImageBytes) ++images;
    }
  };
  read(200);
  const long rss_before = residentKb();
  const ViewStatistics before = server.statistics();
  const int images_before = images;
  read(600);
  const ViewStatistics after = server.statistics();
  const long rss_after = residentKb();
  EXPECT_GE(images - images_before, 100);
  EXPECT_EQ(after.pages, 2);
  // What the server sent is what the reading page read, give or take the one in flight each.
  EXPECT_LE(after.images_sent - before.images_sent,
            static_cast<std::uint64_t>(images - images_before) + 2u);
  EXPECT_LT(rss_after - rss_before, 2000) << "kB";
}

TEST(ViewServer, APortInUseOrAnAddressNotOfThisMachineIsAClearError) {
  auto state = std::make_shared<CountingState>();
  ViewServer first([state](loop::TickRecord& r) { return (*state)(r); }, testConfig());
  ViewConfig config = testConfig();
  config.address.port = first.port();
  try {
    ViewServer second([state](loop::TickRecord& r) { return (*state)(r); }, config);
    ADD_FAILURE() << "a second server on port " << first.port();
  } catch (const ViewError& e) {
    EXPECT_NE(std::string(e.what()).find("Address already in use"), std::string::npos) << e.what();
  }
  config.address = parseViewAddress("192.0.2.1:8765");  // TEST-NET-1: on no machine
  try {
    ViewServer elsewhere([state](loop::TickRecord& r) { return (*state)(r); }, config);
    ADD_FAILURE() << "a server on 192.0.2.1";
  } catch (const ViewError& e) {
    EXPECT_NE(std::string(e.what()).find("192.0.2.1:8765"), std::string::npos) << e.what();
  }
  config = testConfig();
  config.three_dir = "/nonexistent";
  EXPECT_THROW(ViewServer([state](loop::TickRecord& r) { return (*state)(r); }, config), ViewError);
}

}  // namespace
}  // namespace crisp::view
