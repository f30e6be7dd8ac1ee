#include "crisp/view/view_address.hpp"

#include <arpa/inet.h>

#include <stdexcept>

namespace crisp::view {

ViewAddress parseViewAddress(const std::string& text) {
  ViewAddress result;
  std::string port = text;
  if (!text.empty() && text.front() == '[') {
    const auto close = text.find(']');
    if (close == std::string::npos || close + 1 >= text.size() || text[close + 1] != ':')
      throw std::invalid_argument("'" + text + "' is not [IPV6]:PORT");
    result.address = text.substr(1, close - 1);
    result.ipv6 = true;
    port = text.substr(close + 2);
  } else if (const auto colon = text.rfind(':'); colon != std::string::npos) {
    result.address = text.substr(0, colon);
    port = text.substr(colon + 1);
  }
  if (port.empty() || port.size() > 5 ||
      port.find_first_not_of("0123456789") != std::string::npos || std::stoi(port) > 65535)
    throw std::invalid_argument("'" + port + "' is not a TCP port (0..65535; 0: any free port)");
  result.port = std::stoi(port);
  unsigned char bytes[16];
  const int family = result.ipv6 ? AF_INET6 : AF_INET;
  if (inet_pton(family, result.address.c_str(), bytes) != 1)
    throw std::invalid_argument("'" + result.address + "' is not a numeric " +
                                (result.ipv6 ? "IPv6" : "IPv4") +
                                " address (e.g. 127.0.0.1, 0.0.0.0 for every interface, "
                                "[::1]:PORT)");
  return result;
}

bool isWildcard(const ViewAddress& address) {
  return address.address == "0.0.0.0" || address.address == "::";
}

bool isLoopback(const ViewAddress& address) {
  if (address.ipv6) return address.address == "::1";
  return address.address.rfind("127.", 0) == 0;
}

std::string viewUrl(const ViewAddress& address, int port) {
  std::string host = isWildcard(address) ? std::string("127.0.0.1") : address.address;
  if (address.ipv6 && !isWildcard(address)) host = "[" + host + "]";
  return "http://" + host + ":" + std::to_string(port) + "/";
}

}  // namespace crisp::view
