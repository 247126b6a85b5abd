// "host:port" of a listening socket (config ops.metrics_listen): the one rule,
// used by the config check (io) and by the server that binds it (ops).
#pragma once

#include <charconv>
#include <string>

namespace ssrbias::io {

/// "host:port" or "[IPv6 address]:port" → host and port. False (*error says
/// the rule) when malformed; the port must be 1..65535 (0 would pick a random one).
inline bool ParseListenAddress(const std::string& text, std::string* host, int* port, std::string* error) {
  constexpr const char* kForm = "must be host:port or [IPv6 address]:port (\"\" = off)";
  std::string h;
  std::string p;
  if (!text.empty() && text.front() == '[') {
    const auto close = text.find(']');
    if (close == std::string::npos || close + 1 >= text.size() || text[close + 1] != ':') {
      *error = kForm;
      return false;
    }
    h = text.substr(1, close - 1);
    p = text.substr(close + 2);
  } else {
    const auto colon = text.rfind(':');
    if (colon == std::string::npos || text.find(':') != colon) {
      *error = kForm;
      return false;
    }
    h = text.substr(0, colon);
    p = text.substr(colon + 1);
  }
  if (h.empty()) {
    *error = "needs a host (127.0.0.1: this machine only; 0.0.0.0: every interface)";
    return false;
  }
  int v = 0;
  const auto [end, ec] = std::from_chars(p.data(), p.data() + p.size(), v);
  if (p.empty() || ec != std::errc() || end != p.data() + p.size() || v < 1 || v > 65535) {
    *error = "port must be an integer in 1..65535";
    return false;
  }
  *host = h;
  *port = v;
  return true;
}

}  // namespace ssrbias::io
