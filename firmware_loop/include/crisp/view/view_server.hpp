#pragma once
// The live view's server (crisp-run(1), VIEW): HTTP and a WebSocket on one port, on a
// thread of its own (crisp-view, not real time). It serves the page and Debian's three.js
// from disk, and at the path /ws sends each page the scene (the robot's geometry and limits)
// once, then the loop's newest state at the frame rate.
//
// libwebsockets (Debian's libwebsockets-dev 4.1) does the HTTP, the WebSocket protocol and
// the file serving in one C library that is already compiled: the three build trees of CI
// parse no heavy template headers for it (Boost.Beast and websocketpp are header-only over
// Boost.Asio), and its one event loop on one thread fits a reader that must never make the
// loop wait.
//
// The loop never waits on the view: frames come from the state mailbox (a seqlock, whose
// writer never waits for readers), sampled at the frame rate. A page gets a frame only when
// its socket can take one, and only the newest: a slow or stopped page loses frames (counted
// as skipped) and nothing queues up for it beyond the one message in flight.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "crisp/loop/tick_record.hpp"
#include "crisp/view/view_address.hpp"

namespace crisp::view {

// The server could not start (address, port, files): the message names them.
class ViewError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Reads the newest state into the record; returns the number of ticks published so far
// (ControlLoop::latestState).
using StateSource = std::function<std::uint64_t(loop::TickRecord&)>;
// A page's request for something to read, in any mode (a replay's camera images): returns
// false when the message is not such a request, else writes the answer (binary or text) to
// `reply`. Called on the view's thread.
using ReadRequestHandler =
    std::function<bool(const std::string& message, std::string& reply, bool& binary)>;
// A page's control message (JSON text, --view-control): returns why it was refused, empty
// when applied. Called on the view's thread.
using ControlHandler = std::function<std::string(const std::string& message)>;

// The newest images of the run's cameras (--camera), one binary message per camera (a
// little-endian uint32 header length, the header's JSON {"camera", "name", "width", "height",
// "t"}, then height x width x 3 bytes of RGB, rows from the top), and their number.
struct ViewImages {
  std::uint64_t number = 0;  // 0: none yet
  std::vector<std::string> messages;
};
// Called on the view's thread at its frame rate: replaces `newest` when it has newer images
// (true), else leaves it.
using ImageSource = std::function<bool(ViewImages& newest)>;

struct ViewConfig {
  ViewAddress address;
  double frame_rate_hz = 30.0;
  std::string page_dir;    // index.html and its scripts
  std::string three_dir;   // three.min.js and examples/ (Debian: /usr/share/javascript/three)
  std::string scene_json;  // the first message to every page
  // Sent to every page after the scene, in order (a replay's frames: crisp view FILE). With
  // no state source (null), pages get nothing else but the replies and the end.
  std::vector<std::string> replay_messages;
  // Adds fields to each state message (each with its leading comma), on the view's thread:
  // what the loop's record does not hold (the simulator's contacts). Null: none.
  std::function<void(std::string& fields)> frame_extra;
  // The cameras' images, sent to each page as it can take them (a page that is not reading
  // gets the newest later, never a queue). Null: no cameras.
  ImageSource images;
  ControlHandler control;           // null: read only (a page's requests are refused)
  ReadRequestHandler read_request;  // null: none
};

struct ViewStatistics {
  std::uint64_t frames = 0;       // states sampled and formatted
  std::uint64_t sent = 0;         // frames written to pages
  std::uint64_t skipped = 0;      // frames a page was not ready for (lost, never queued)
  std::uint64_t images_sent = 0;  // camera images written to pages
  std::uint64_t refused = 0;      // WebSocket handshakes refused (origin, path)
  std::uint64_t control_applied = 0;
  std::uint64_t control_refused = 0;
  int pages = 0;  // connected now
};

class ViewServer {
 public:
  // Binds the port (ViewError naming the address and why: in use, not an address of this
  // machine, files missing). Nothing is sent before start().
  ViewServer(StateSource state, ViewConfig config);
  ~ViewServer();  // stops
  ViewServer(const ViewServer&) = delete;
  ViewServer& operator=(const ViewServer&) = delete;

  void start();
  // Sends every page the newest state and an end message (waiting at most 0.5 s for pages
  // that are not reading), closes them and joins the thread. Idempotent.
  void stop();

  int port() const noexcept;
  std::string url() const;
  ViewStatistics statistics() const noexcept;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace crisp::view
