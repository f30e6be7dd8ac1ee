#pragma once
// Where `--view [ADDRESS:]PORT` listens: an IPv4 or IPv6 address (IPv6 in brackets,
// "[::1]:8765") and a TCP port; the address defaults to loopback, so a view is never on the
// network unless asked for.
#include <string>

namespace crisp::view {

inline constexpr const char* kDefaultViewAddress = "127.0.0.1";

struct ViewAddress {
  std::string address = kDefaultViewAddress;  // numeric, without brackets
  int port = 0;                               // 0: any free port (printed in the URL)
  bool ipv6 = false;
};

// Throws std::invalid_argument saying what is wrong with `text` (not a port, not an address).
ViewAddress parseViewAddress(const std::string& text);

// The address is every interface (0.0.0.0 or ::), not one.
bool isWildcard(const ViewAddress& address);
// The address is on the loopback range (127.0.0.0/8, ::1).
bool isLoopback(const ViewAddress& address);

// The page's URL once bound to `port`: http://ADDRESS:PORT/ (a wildcard as 127.0.0.1).
std::string viewUrl(const ViewAddress& address, int port);

}  // namespace crisp::view
