#pragma once
// Which pages may open the view's WebSocket. A browser sends the Origin of the page that
// opens a WebSocket, and any page may try to open one to 127.0.0.1: only the view's own page
// may read the robot's state (and, with --view-control, move it). The origins allowed are
// those the page itself is served from: http://ADDRESS:PORT, and on loopback also the other
// loopback names (localhost, 127.0.0.1, [::1]); a page reached through another host name (a
// DNS name rebound to 127.0.0.1) is refused. Bound to every interface (0.0.0.0), the page is
// reached by names the server cannot know: then the Origin must name the Host the request was
// sent to. A request without Origin does not come from a page (a program on the machine: it
// could open the port anyway) and is allowed.
#include <string>
#include <string_view>

#include "crisp/view/view_address.hpp"

namespace crisp::view {

// origin, host: the request's Origin and Host headers (empty when absent).
bool originAllowed(const ViewAddress& address, int port, std::string_view origin,
                   std::string_view host);

}  // namespace crisp::view
