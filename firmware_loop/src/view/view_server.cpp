#include "crisp/view/view_server.hpp"

#include <arpa/inet.h>
#include <libwebsockets.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <vector>

#include "crisp/view/origin_check.hpp"
#include "crisp/view/view_frame.hpp"

namespace crisp::view {
namespace {

constexpr const char* kProtocolName = "crisp-view";
constexpr const char* kSocketPath = "/ws";
constexpr std::size_t kMaxIncoming = 64 * 1024;  // a control message is a few hundred bytes
constexpr std::chrono::milliseconds kStopGrace{500};
// A page's socket buffer: a few seconds of frames at 30 Hz. Fixed, so the kernel's
// autotuning (up to 4 MB a socket) does not queue minutes of frames for a page that is not
// reading: past this the page skips frames.
constexpr int kPageSendBuffer = 64 * 1024;

void logLine(int /*level*/, const char* line) { std::cerr << "crisp view: " << line; }

// libwebsockets reports a port it cannot bind in its log only: bind it here first, so the
// error says why (the port stays free for the server: SO_REUSEADDR as libwebsockets sets).
void checkBindable(const ViewAddress& address) {
  const std::string where = (address.ipv6 ? "[" + address.address + "]" : address.address) + ":" +
                            std::to_string(address.port);
  const int fd = socket(address.ipv6 ? AF_INET6 : AF_INET, SOCK_STREAM, 0);
  if (fd < 0) throw ViewError("cannot open a socket for " + where + ": " + std::strerror(errno));
  const int one = 1;
  setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  int status = -1;
  if (address.ipv6) {
    sockaddr_in6 a{};
    a.sin6_family = AF_INET6;
    a.sin6_port = htons(static_cast<std::uint16_t>(address.port));
    inet_pton(AF_INET6, address.address.c_str(), &a.sin6_addr);
    status = bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a));
  } else {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(address.port));
    inet_pton(AF_INET, address.address.c_str(), &a.sin_addr);
    status = bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a));
  }
  const int error = errno;
  close(fd);
  if (status != 0) throw ViewError("cannot listen on " + where + ": " + std::strerror(error));
}

std::string header(lws* wsi, lws_token_indexes token) {
  const int length = lws_hdr_total_length(wsi, token);
  if (length <= 0) return {};
  std::string value(static_cast<std::size_t>(length) + 1, '\0');
  const int copied = lws_hdr_copy(wsi, value.data(), length + 1, token);
  value.resize(copied > 0 ? static_cast<std::size_t>(copied) : 0);
  return value;
}

int serviceCallback(lws* wsi, lws_callback_reasons reason, void* user, void* in, std::size_t len);

}  // namespace

struct ViewServer::Impl {
  struct Page {
    std::uint64_t last_frame = 0;  // the frame number this page got last
    bool scene_sent = false;
    std::size_t replay_sent = 0;     // of config.replay_messages
    std::uint64_t image_number = 0;  // the camera images it has all of
    std::size_t image_next = 0;      // the next camera of images.number to send
    bool ended = false;
    std::string reply;  // an answer to its control message, not yet sent
    bool reply_binary = false;
    std::string incoming;  // a message arriving in fragments
  };
  struct Timer {
    lws_sorted_usec_list_t sul;  // first: the callback gets its address
    Impl* impl;
  };

  StateSource state;
  ViewConfig config;
  std::string page_dir, three_dir;  // the mounts point into these
  lws_protocols protocols[2] = {};
  lws_http_mount page_mount{}, three_mount{};
  lws_context* context = nullptr;
  lws_vhost* vhost = nullptr;
  int port = 0;
  std::thread thread;
  std::atomic<bool> stop_requested{false};

  // The service thread's own.
  Timer timer{};
  lws_usec_t period_us = 33333;
  bool stopping = false;
  std::chrono::steady_clock::time_point stop_deadline;
  ViewFrame frame;
  std::string frame_text;
  std::uint64_t frame_number = 0;
  std::uint64_t last_ticks = 0;
  loop::TickRecord record;
  std::vector<unsigned char> out;
  std::map<lws*, Page> pages;
  ViewImages images;

  std::atomic<std::uint64_t> frames{0}, sent{0}, skipped{0}, refused{0}, applied{0},
      control_refused{0}, images_sent{0};
  std::atomic<int> page_count{0};

  bool admit(lws* wsi) {
    const std::string uri = header(wsi, WSI_TOKEN_GET_URI);
    const std::string origin = header(wsi, WSI_TOKEN_ORIGIN);
    if (uri == kSocketPath &&
        originAllowed(config.address, port, origin, header(wsi, WSI_TOKEN_HOST)))
      return true;
    ++refused;
    std::cerr << "crisp view: refused a WebSocket at '" << uri << "' from origin '" << origin
              << "'\n";
    return false;
  }

  // One message per writable callback (libwebsockets' rule); false: close the page. What the
  // socket does not take at once libwebsockets keeps (this one message) and calls the page
  // writable again only when it is gone.
  bool send(lws* wsi, const std::string& text, lws_write_protocol kind = LWS_WRITE_TEXT) {
    out.resize(LWS_PRE + text.size());
    std::memcpy(out.data() + LWS_PRE, text.data(), text.size());
    return lws_write(wsi, out.data() + LWS_PRE, text.size(), kind) >= static_cast<int>(text.size());
  }

  int writable(lws* wsi) {
    const auto found = pages.find(wsi);
    if (found == pages.end()) return 0;
    Page& page = found->second;
    bool ok = true;
    if (!page.scene_sent) {
      ok = send(wsi, config.scene_json);
      page.scene_sent = true;
    } else if (!page.reply.empty()) {
      ok = send(wsi, page.reply, page.reply_binary ? LWS_WRITE_BINARY : LWS_WRITE_TEXT);
      page.reply.clear();
    } else if (page.replay_sent < config.replay_messages.size()) {
      ok = send(wsi, config.replay_messages[page.replay_sent++]);
    } else if (page.last_frame < frame_number) {
      ok = send(wsi, frame_text);
      page.last_frame = frame_number;
      ++sent;
    } else if (page.image_number < images.number && !images.messages.empty() && !stopping) {
      if (page.image_next >= images.messages.size()) page.image_next = 0;  // a newer set
      ok = send(wsi, images.messages[page.image_next++], LWS_WRITE_BINARY);
      ++images_sent;
      if (page.image_next == images.messages.size()) {
        page.image_number = images.number;
        page.image_next = 0;
      }
    } else if (stopping && !page.ended) {
      ok = send(wsi, "{\"type\":\"end\"}");
      page.ended = true;
    } else if (stopping) {
      lws_close_reason(wsi, LWS_CLOSE_STATUS_NORMAL, nullptr, 0);
      return -1;
    } else {
      return 0;
    }
    if (!ok) return -1;
    lws_callback_on_writable(wsi);  // what else it is owed: the next message, or nothing
    return 0;
  }

  void receive(lws* wsi, const void* in, std::size_t len) {
    const auto found = pages.find(wsi);
    if (found == pages.end()) return;
    Page& page = found->second;
    if (page.incoming.size() + len <= kMaxIncoming)
      page.incoming.append(static_cast<const char*>(in), len);
    if (!lws_is_final_fragment(wsi) || lws_remaining_packet_payload(wsi) > 0) return;
    std::string answer;
    bool binary = false;
    if (config.read_request && page.incoming.size() < kMaxIncoming &&
        config.read_request(page.incoming, answer, binary)) {
      page.incoming.clear();
      page.reply = std::move(answer);
      page.reply_binary = binary;
      lws_callback_on_writable(wsi);
      return;
    }
    std::string refusal;
    if (!config.control) {
      refusal = "the view is read only (--view-control lets the page change the run)";
    } else if (page.incoming.size() >= kMaxIncoming) {
      refusal = "message too long";
    } else {
      try {
        refusal = config.control(page.incoming);
      } catch (const std::exception& e) {
        refusal = e.what();
      }
    }
    page.incoming.clear();
    (refusal.empty() ? applied : control_refused)++;
    nlohmann::json reply = {{"type", "reply"}, {"ok", refusal.empty()}};
    if (!refusal.empty()) reply["error"] = refusal;
    page.reply = reply.dump();
    page.reply_binary = false;
    lws_callback_on_writable(wsi);
  }

  void sample() {
    if (config.images && config.images(images))
      lws_callback_on_writable_all_protocol(context, &protocols[0]);
    if (!state) return;  // a replay: its frames went out after the scene
    const std::uint64_t ticks = state(record);
    if (ticks == 0 || ticks == last_ticks) return;
    last_ticks = ticks;
    // The frame replaced now is lost to every page that has not taken it.
    for (const auto& [wsi, page] : pages)
      if (page.last_frame < frame_number) ++skipped;
    frame_text = frame.format(record, ticks);
    if (config.frame_extra) {
      frame_text.pop_back();  // the closing brace, after the extra fields
      config.frame_extra(frame_text);
      frame_text += '}';
    }
    ++frame_number;
    ++frames;
    lws_callback_on_writable_all_protocol(context, &protocols[0]);
  }

  static void onTimer(lws_sorted_usec_list_t* sul) {
    Impl* impl = reinterpret_cast<Timer*>(sul)->impl;
    impl->sample();
    lws_sul_schedule(impl->context, 0, sul, onTimer, impl->period_us);
  }

  void onWake() {
    if (!stop_requested.load() || stopping) return;
    stopping = true;
    stop_deadline = std::chrono::steady_clock::now() + kStopGrace;
    sample();  // the last state, once more
    lws_callback_on_writable_all_protocol(context, &protocols[0]);
  }

  void run() {
    timer.impl = this;
    lws_sul_schedule(context, 0, &timer.sul, onTimer, 1);
    while (true) {
      if (lws_service(context, 0) < 0) break;
      if (stopping && (pages.empty() || std::chrono::steady_clock::now() > stop_deadline)) break;
    }
    lws_sul_cancel(&timer.sul);
  }
};

namespace {

int serviceCallback(lws* wsi, lws_callback_reasons reason, void* user, void* in, std::size_t len) {
  auto* impl = static_cast<ViewServer::Impl*>(lws_context_user(lws_get_context(wsi)));
  switch (reason) {
    case LWS_CALLBACK_FILTER_PROTOCOL_CONNECTION:
      return impl->admit(wsi) ? 0 : 1;
    case LWS_CALLBACK_ESTABLISHED: {
      ViewServer::Impl::Page page;
      page.last_frame = impl->frame_number > 0 ? impl->frame_number - 1 : 0;  // the newest next
      impl->pages.emplace(wsi, page);
      const int fd = lws_get_socket_fd(wsi);
      setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &kPageSendBuffer, sizeof(kPageSendBuffer));
      impl->page_count = static_cast<int>(impl->pages.size());
      lws_callback_on_writable(wsi);
      return 0;
    }
    case LWS_CALLBACK_CLOSED:
      impl->pages.erase(wsi);
      impl->page_count = static_cast<int>(impl->pages.size());
      return 0;
    case LWS_CALLBACK_SERVER_WRITEABLE:
      return impl->writable(wsi);
    case LWS_CALLBACK_RECEIVE:
      impl->receive(wsi, in, len);
      return 0;
    case LWS_CALLBACK_EVENT_WAIT_CANCELLED:
      impl->onWake();
      return 0;
    default:
      return lws_callback_http_dummy(wsi, reason, user, in, len);
  }
}

}  // namespace

ViewServer::ViewServer(StateSource state, ViewConfig config) : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.state = std::move(state);
  s.config = std::move(config);
  if (!(s.config.frame_rate_hz > 0.0 && s.config.frame_rate_hz <= 1000.0))
    throw ViewError("the view's frame rate must be within (0, 1000] Hz");
  s.period_us = static_cast<lws_usec_t>(1e6 / s.config.frame_rate_hz);
  namespace fs = std::filesystem;
  if (!fs::is_regular_file(fs::path(s.config.page_dir) / "index.html"))
    throw ViewError("the view's page is missing: no index.html in '" + s.config.page_dir + "'");
  if (!fs::is_regular_file(fs::path(s.config.three_dir) / "three.min.js"))
    throw ViewError("three.js is missing: no three.min.js in '" + s.config.three_dir +
                    "' (Debian's package libjs-three installs it)");
  // libwebsockets wants absolute folders without a trailing slash.
  s.page_dir = fs::absolute(s.config.page_dir).lexically_normal().string();
  s.three_dir = fs::absolute(s.config.three_dir).lexically_normal().string();
  for (std::string* dir : {&s.page_dir, &s.three_dir})
    while (dir->size() > 1 && dir->back() == '/') dir->pop_back();
  if (s.config.address.port != 0) checkBindable(s.config.address);

  s.protocols[0].name = kProtocolName;
  s.protocols[0].callback = serviceCallback;
  s.three_mount.mountpoint = "/three";
  s.three_mount.mountpoint_len = 6;
  s.three_mount.origin = s.three_dir.c_str();
  s.three_mount.def = "three.min.js";
  s.three_mount.origin_protocol = LWSMPRO_FILE;
  s.page_mount.mount_next = &s.three_mount;
  s.page_mount.mountpoint = "/";
  s.page_mount.mountpoint_len = 1;
  s.page_mount.origin = s.page_dir.c_str();
  s.page_mount.def = "index.html";
  s.page_mount.origin_protocol = LWSMPRO_FILE;

  lws_set_log_level(LLL_ERR, logLine);
  lws_context_creation_info info{};
  info.options = LWS_SERVER_OPTION_EXPLICIT_VHOSTS;
  info.user = &s;
  info.port = CONTEXT_PORT_NO_LISTEN;
  s.context = lws_create_context(&info);
  if (s.context == nullptr) throw ViewError("libwebsockets could not start");
  lws_context_creation_info vhost{};
  vhost.vhost_name = "crisp-view";
  vhost.port = s.config.address.port;
  vhost.iface = s.config.address.address.c_str();
  vhost.protocols = s.protocols;
  vhost.mounts = &s.page_mount;
  if (!s.config.address.ipv6) vhost.options = LWS_SERVER_OPTION_DISABLE_IPV6;
  s.vhost = lws_create_vhost(s.context, &vhost);
  if (s.vhost == nullptr) {
    lws_context_destroy(s.context);
    s.context = nullptr;
    throw ViewError("cannot listen on " + s.config.address.address + ":" +
                    std::to_string(s.config.address.port));
  }
  s.port = lws_get_vhost_listen_port(s.vhost);
}

ViewServer::~ViewServer() {
  stop();
  if (impl_->context != nullptr) lws_context_destroy(impl_->context);
}

void ViewServer::start() {
  Impl& s = *impl_;
  if (s.thread.joinable() || s.stop_requested) return;
  s.thread = std::thread([&s] {
    pthread_setname_np(pthread_self(), "crisp-view");
    s.run();
  });
}

void ViewServer::stop() {
  Impl& s = *impl_;
  s.stop_requested = true;
  if (!s.thread.joinable()) return;
  lws_cancel_service(s.context);
  s.thread.join();
}

int ViewServer::port() const noexcept { return impl_->port; }

std::string ViewServer::url() const { return viewUrl(impl_->config.address, impl_->port); }

ViewStatistics ViewServer::statistics() const noexcept {
  const Impl& s = *impl_;
  ViewStatistics v;
  v.frames = s.frames;
  v.sent = s.sent;
  v.skipped = s.skipped;
  v.images_sent = s.images_sent;
  v.refused = s.refused;
  v.control_applied = s.applied;
  v.control_refused = s.control_refused;
  v.pages = s.page_count;
  return v;
}

}  // namespace crisp::view
