#pragma once
// One end of a CAN bus as a file descriptor: a raw SocketCAN socket bound to an interface,
// or one end of a socketpair(AF_UNIX, SOCK_SEQPACKET), which carries one struct can_frame
// per record with the same read/write/poll behaviour (the emulated bus and the tests).
// send() and receive() never block, allocate or throw: the backend calls them in the tick.
#include <linux/can.h>

#include <string>
#include <utility>

#include "crisp/can/mit_codec.hpp"

namespace crisp::can {

enum class SendResult {
  kSent,
  kBusy,    // transmit queue full (EAGAIN, ENOBUFS): this frame is lost
  kFailed,  // the interface is down or the peer is gone
};

enum class ReceiveResult {
  kFrame,      // a well-formed classic frame (len <= 8)
  kEmpty,      // nothing waiting
  kMalformed,  // a record that is not one struct can_frame (wrong size, len > 8)
  kClosed,     // the peer closed its end (socketpair)
  kFailed,
};

class CanSocket {
 public:
  CanSocket() = default;
  // Takes ownership of fd (made non-blocking); name is used in messages (e.g. "can0").
  CanSocket(int fd, std::string name);
  ~CanSocket();
  CanSocket(CanSocket&& other) noexcept;
  CanSocket& operator=(CanSocket&& other) noexcept;
  CanSocket(const CanSocket&) = delete;
  CanSocket& operator=(const CanSocket&) = delete;

  // A raw CAN socket on a SocketCAN interface. Throws CanError: no CAN support in the
  // kernel (EAFNOSUPPORT; the message points to the emulator), no such interface, ...
  static CanSocket open(const std::string& interface);
  // Two connected ends, both named name: the host's and the motors'.
  static std::pair<CanSocket, CanSocket> pair(const std::string& name);

  bool isOpen() const { return fd_ >= 0; }
  int fd() const { return fd_; }
  const std::string& name() const { return name_; }
  int lastErrno() const { return last_errno_; }

  SendResult send(const can_frame& frame) noexcept;
  ReceiveResult receive(can_frame& frame) noexcept;
  void close() noexcept;

 private:
  int fd_ = -1;
  std::string name_;
  int last_errno_ = 0;
};

// A classic data frame with a standard 11-bit id.
can_frame makeFrame(std::uint32_t id, const std::uint8_t* data, std::uint8_t len) noexcept;

// The payload of a frame: its first len bytes (at most 8), zeros after them.
FrameData frameData(const can_frame& frame) noexcept;

}  // namespace crisp::can
