#include "crisp/can/can_socket.hpp"

#include <fcntl.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "crisp/can/can_error.hpp"

namespace crisp::can {
namespace {

std::string errnoText(int error) { return std::strerror(error); }

void makeNonBlocking(int fd) {
  const int flags = ::fcntl(fd, F_GETFL, 0);
  if (flags >= 0) ::fcntl(fd, F_SETFL, flags | O_NONBLOCK);
}

}  // namespace

CanSocket::CanSocket(int fd, std::string name) : fd_(fd), name_(std::move(name)) {
  if (fd_ >= 0) makeNonBlocking(fd_);
}

CanSocket::~CanSocket() { close(); }

CanSocket::CanSocket(CanSocket&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)),
      name_(std::move(other.name_)),
      last_errno_(other.last_errno_) {}

CanSocket& CanSocket::operator=(CanSocket&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = std::exchange(other.fd_, -1);
    name_ = std::move(other.name_);
    last_errno_ = other.last_errno_;
  }
  return *this;
}

CanSocket CanSocket::open(const std::string& interface) {
  if (interface.empty() || interface.size() >= IFNAMSIZ)
    throw CanError("'" + interface + "' is not a network interface name");
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    const int error = errno;
    if (error == EAFNOSUPPORT) {
      throw CanError(
          "this kernel has no CAN support (socket(PF_CAN, SOCK_RAW, CAN_RAW): " + errnoText(error) +
          "), so " + interface +
          " cannot be opened; load the modules (modprobe can_raw; for a virtual bus modprobe vcan) "
          "or use the emulated motor bus: crisp run --backend can --can-emulate");
    }
    throw CanError("cannot open a CAN socket for " + interface + ": " + errnoText(error));
  }
  CanSocket socket(fd, interface);
  const unsigned index = ::if_nametoindex(interface.c_str());
  if (index == 0) {
    throw CanError("no network interface '" + interface + "' (" + errnoText(errno) +
                   "); list them with 'ip link', bring a CAN interface up with "
                   "'ip link set " +
                   interface + " up type can bitrate 1000000', or use --can-emulate");
  }
  sockaddr_can address{};
  address.can_family = AF_CAN;
  address.can_ifindex = static_cast<int>(index);
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    throw CanError("cannot bind a CAN socket to " + interface + ": " + errnoText(errno) +
                   " (is it a CAN interface, and up?)");
  }
  return socket;
}

std::pair<CanSocket, CanSocket> CanSocket::pair(const std::string& name) {
  int fds[2];
  if (::socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds) != 0)
    throw CanError("socketpair(AF_UNIX, SOCK_SEQPACKET) for the emulated bus " + name + ": " +
                   errnoText(errno));
  return {CanSocket(fds[0], name), CanSocket(fds[1], name)};
}

SendResult CanSocket::send(const can_frame& frame) noexcept {
  if (fd_ < 0) return SendResult::kFailed;
  const ssize_t sent = ::send(fd_, &frame, sizeof frame, MSG_DONTWAIT | MSG_NOSIGNAL);
  if (sent == static_cast<ssize_t>(sizeof frame)) return SendResult::kSent;
  last_errno_ = sent < 0 ? errno : EMSGSIZE;
  if (last_errno_ == EAGAIN || last_errno_ == EWOULDBLOCK || last_errno_ == ENOBUFS ||
      last_errno_ == EINTR)
    return SendResult::kBusy;
  return SendResult::kFailed;
}

ReceiveResult CanSocket::receive(can_frame& frame) noexcept {
  if (fd_ < 0) return ReceiveResult::kFailed;
  // MSG_TRUNC makes recv return the record's real size, so a longer record shows.
  const ssize_t size = ::recv(fd_, &frame, sizeof frame, MSG_DONTWAIT | MSG_TRUNC);
  if (size < 0) {
    last_errno_ = errno;
    if (last_errno_ == EAGAIN || last_errno_ == EWOULDBLOCK || last_errno_ == EINTR)
      return ReceiveResult::kEmpty;
    return ReceiveResult::kFailed;
  }
  if (size == 0) return ReceiveResult::kClosed;
  if (size != static_cast<ssize_t>(sizeof frame) || frame.len > CAN_MAX_DLEN)
    return ReceiveResult::kMalformed;
  return ReceiveResult::kFrame;
}

void CanSocket::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

can_frame makeFrame(std::uint32_t id, const std::uint8_t* data, std::uint8_t len) noexcept {
  can_frame frame{};
  frame.can_id = id & CAN_SFF_MASK;
  frame.len = len > CAN_MAX_DLEN ? CAN_MAX_DLEN : len;
  for (std::uint8_t i = 0; i < frame.len; ++i) frame.data[i] = data[i];
  return frame;
}

FrameData frameData(const can_frame& frame) noexcept {
  FrameData data{};
  for (std::uint8_t i = 0; i < frame.len && i < CAN_MAX_DLEN; ++i) data[i] = frame.data[i];
  return data;
}

}  // namespace crisp::can
