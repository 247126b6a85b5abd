// UDP sockets for ASTERIX over the network (ssrbias-asterix-bridge): IPv4,
// unicast or multicast, POSIX. No DDS here.
//
// A receive endpoint "ADDR:PORT" binds PORT; ADDR is the local address to
// bind (0.0.0.0 every interface, 127.0.0.1 this host only) or, for a
// multicast group (224.0.0.0/4), the group to join on `interface` (the local
// address of the interface, 0.0.0.0 = the kernel's choice). Several
// endpoints are polled together: per-radar ports or one shared port.
// A send endpoint "ADDR:PORT" is a unicast or multicast destination.
#pragma once

#include <chrono>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace ssrbias::io {

struct UdpEndpoint {
  std::string host;  ///< dotted IPv4
  int port = 0;
  [[nodiscard]] std::string ToString() const { return host + ":" + std::to_string(port); }
};

/// "a.b.c.d:port" → endpoint; false with *error when malformed (not IPv4, port 0).
[[nodiscard]] bool ParseUdpEndpoint(const std::string& text, UdpEndpoint* out, std::string* error);

/// Receives datagrams on one or more endpoints.
class UdpReceiver {
 public:
  /// Binds every endpoint (SO_REUSEADDR; receive buffer `rcvbuf_bytes`).
  /// Throws IoError naming the endpoint when one cannot be bound or joined.
  UdpReceiver(const std::vector<UdpEndpoint>& endpoints, const std::string& interface = "0.0.0.0",
              int rcvbuf_bytes = 4 << 20);
  ~UdpReceiver();
  UdpReceiver(const UdpReceiver&) = delete;
  UdpReceiver& operator=(const UdpReceiver&) = delete;

  /// Waits up to `timeout` for a datagram; copies it into *buffer (resized to
  /// its length) and sets *endpoint to the index of the endpoint it came on.
  /// false on timeout or EINTR. A datagram longer than the buffer's capacity
  /// is cut (*truncated = true).
  bool Receive(std::chrono::milliseconds timeout, std::vector<std::uint8_t>* buffer, std::size_t* endpoint,
               bool* truncated);

 private:
  std::vector<int> fds_;
  std::size_t next_ = 0;  // round-robin start, so one busy port cannot starve another
};

/// Sends datagrams to one destination.
class UdpSender {
 public:
  /// Throws IoError. Multicast: TTL `ttl`, sent out of `interface`, looped back.
  explicit UdpSender(const UdpEndpoint& to, int ttl = 1, const std::string& interface = "0.0.0.0");
  ~UdpSender();
  UdpSender(const UdpSender&) = delete;
  UdpSender& operator=(const UdpSender&) = delete;
  /// false when the kernel refused it (counted by the caller).
  bool Send(std::span<const std::uint8_t> datagram);

 private:
  int fd_ = -1;
  std::vector<std::uint8_t> address_;  // sockaddr_in
};

}  // namespace ssrbias::io
