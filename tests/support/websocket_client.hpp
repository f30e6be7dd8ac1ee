#pragma once
// A minimal WebSocket client for tests (RFC 6455 over a blocking TCP socket on loopback):
// the opening handshake with a chosen Origin, text frames in (unmasked, as a server sends)
// and out (masked, as a client must). Enough to play a page without a browser.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>
#include <optional>
#include <string>

namespace crisp::test {

class WebSocketClient {
 public:
  // Connects to 127.0.0.1:port; receive_buffer > 0 shrinks the socket's receive buffer first
  // (a page that reads slowly fills it sooner).
  explicit WebSocketClient(int port, int receive_buffer = 0) {
    fd_ = socket(AF_INET, SOCK_STREAM, 0);
    if (receive_buffer > 0)
      setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &receive_buffer, sizeof(receive_buffer));
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(static_cast<std::uint16_t>(port));
    inet_pton(AF_INET, "127.0.0.1", &a.sin_addr);
    connected_ = connect(fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a)) == 0;
    port_ = port;
  }
  ~WebSocketClient() {
    if (fd_ >= 0) close(fd_);
  }
  WebSocketClient(const WebSocketClient&) = delete;
  WebSocketClient& operator=(const WebSocketClient&) = delete;

  // Sends the upgrade request; returns the status line of the answer ("HTTP/1.1 101 ..."),
  // empty when the server closed without one. origin empty: no Origin header.
  std::string handshake(const std::string& origin, const std::string& path = "/ws") {
    if (!connected_) return {};
    std::string request = "GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port_) +
                          "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                          "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
                          "Sec-WebSocket-Version: 13\r\n";
    if (!origin.empty()) request += "Origin: " + origin + "\r\n";
    request += "\r\n";
    if (!sendAll(request)) return {};
    std::string answer;
    char c;
    while (answer.find("\r\n\r\n") == std::string::npos) {
      if (!readExact(&c, 1, 5000)) break;
      answer += c;
    }
    return answer.substr(0, answer.find("\r\n"));
  }

  // The next text message (control frames skipped); empty optional on close or timeout.
  std::optional<std::string> receive(int timeout_ms = 5000) {
    std::string message;
    while (true) {
      unsigned char head[2];
      if (!readExact(head, 2, timeout_ms)) return std::nullopt;
      const int opcode = head[0] & 0x0f;
      std::uint64_t length = head[1] & 0x7f;
      if (length == 126) {
        unsigned char l[2];
        if (!readExact(l, 2, timeout_ms)) return std::nullopt;
        length = (std::uint64_t{l[0]} << 8) | l[1];
      } else if (length == 127) {
        unsigned char l[8];
        if (!readExact(l, 8, timeout_ms)) return std::nullopt;
        length = 0;
        for (unsigned char b : l) length = (length << 8) | b;
      }
      std::string payload(length, '\0');
      if (length > 0 && !readExact(payload.data(), length, timeout_ms)) return std::nullopt;
      if (opcode == 0x8) return std::nullopt;  // close
      if (opcode == 0x9 || opcode == 0xa) continue;
      message += payload;
      if (head[0] & 0x80) return message;
    }
  }

  bool sendText(const std::string& text) {
    std::string frame;
    frame += static_cast<char>(0x81);
    const unsigned char mask[4] = {0x12, 0x34, 0x56, 0x78};
    if (text.size() < 126) {
      frame += static_cast<char>(0x80 | text.size());
    } else {
      frame += static_cast<char>(0x80 | 126);
      frame += static_cast<char>((text.size() >> 8) & 0xff);
      frame += static_cast<char>(text.size() & 0xff);
    }
    frame.append(reinterpret_cast<const char*>(mask), 4);
    for (std::size_t i = 0; i < text.size(); ++i)
      frame += static_cast<char>(text[i] ^ static_cast<char>(mask[i % 4]));
    return sendAll(frame);
  }

 private:
  bool sendAll(const std::string& data) {
    std::size_t done = 0;
    while (done < data.size()) {
      const ssize_t n = ::send(fd_, data.data() + done, data.size() - done, MSG_NOSIGNAL);
      if (n <= 0) return false;
      done += static_cast<std::size_t>(n);
    }
    return true;
  }
  bool readExact(void* out, std::size_t n, int timeout_ms) {
    auto* p = static_cast<char*>(out);
    while (n > 0) {
      pollfd pfd{fd_, POLLIN, 0};
      if (poll(&pfd, 1, timeout_ms) <= 0) return false;
      const ssize_t got = ::recv(fd_, p, n, 0);
      if (got <= 0) return false;
      p += got;
      n -= static_cast<std::size_t>(got);
    }
    return true;
  }

  int fd_ = -1;
  int port_ = 0;
  bool connected_ = false;
};

}  // namespace crisp::test
