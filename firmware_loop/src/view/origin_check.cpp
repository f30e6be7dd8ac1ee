#include "crisp/view/origin_check.hpp"

#include <algorithm>
#include <cctype>
#include <vector>

namespace crisp::view {
namespace {

std::string lower(std::string_view text) {
  std::string result(text);
  std::transform(result.begin(), result.end(), result.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return result;
}

}  // namespace

bool originAllowed(const ViewAddress& address, int port, std::string_view origin,
                   std::string_view host) {
  if (origin.empty()) return true;
  const std::string given = lower(origin);
  const std::string suffix = ":" + std::to_string(port);
  if (isWildcard(address)) return !host.empty() && given == "http://" + lower(host);
  std::vector<std::string> hosts = {address.ipv6 ? "[" + address.address + "]" : address.address};
  if (isLoopback(address)) hosts.insert(hosts.end(), {"localhost", "127.0.0.1", "[::1]"});
  return std::any_of(hosts.begin(), hosts.end(),
                     [&](const std::string& h) { return given == "http://" + h + suffix; });
}

}  // namespace crisp::view
