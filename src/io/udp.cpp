// UDP sockets (see ssrbias/io/udp.hpp).
#include "ssrbias/io/udp.hpp"

#include "ssrbias/io/csv_reader.hpp"  // IoError
#include "ssrbias/io/listen_address.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace ssrbias::io {
namespace {

bool ToAddress(const std::string& host, in_addr* out) { return ::inet_pton(AF_INET, host.c_str(), out) == 1; }

bool IsMulticast(const in_addr& a) { return (ntohl(a.s_addr) >> 28) == 0xE; }

[[noreturn]] void Throw(const std::string& what) { throw IoError(what + ": " + std::strerror(errno)); }

}  // namespace

bool ParseUdpEndpoint(const std::string& text, UdpEndpoint* out, std::string* error) {
  std::string host;
  int port = 0;
  if (!ParseListenAddress(text, &host, &port, error)) return false;
  in_addr a{};
  if (!ToAddress(host, &a)) {
    *error = "host must be a dotted IPv4 address";
    return false;
  }
  out->host = host;
  out->port = port;
  return true;
}

UdpReceiver::UdpReceiver(const std::vector<UdpEndpoint>& endpoints, const std::string& interface, int rcvbuf_bytes) {
  in_addr ifaddr{};
  if (!ToAddress(interface, &ifaddr)) throw IoError("multicast interface " + interface + ": not a dotted IPv4 address");
  for (const UdpEndpoint& e : endpoints) {
    in_addr a{};
    if (!ToAddress(e.host, &a)) throw IoError("udp " + e.ToString() + ": not a dotted IPv4 address");
    const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    if (fd < 0) Throw("udp " + e.ToString() + ": socket");
    fds_.push_back(fd);
    const int one = 1;
    (void)::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    (void)::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf_bytes, sizeof rcvbuf_bytes);
    sockaddr_in sa{};
    sa.sin_family = AF_INET;
    sa.sin_port = htons(static_cast<std::uint16_t>(e.port));
    sa.sin_addr = a;  // a group: bind the group address, so only its datagrams arrive
    if (::bind(fd, reinterpret_cast<const sockaddr*>(&sa), sizeof sa) != 0) Throw("udp " + e.ToString() + ": bind");
    if (IsMulticast(a)) {
      ip_mreq m{};
      m.imr_multiaddr = a;
      m.imr_interface = ifaddr;
      if (::setsockopt(fd, IPPROTO_IP, IP_ADD_MEMBERSHIP, &m, sizeof m) != 0) {
        Throw("udp " + e.ToString() + ": joining the group on " + interface);
      }
    }
  }
}

UdpReceiver::~UdpReceiver() {
  for (int fd : fds_) ::close(fd);
}

bool UdpReceiver::Receive(std::chrono::milliseconds timeout, std::vector<std::uint8_t>* buffer, std::size_t* endpoint,
                          bool* truncated) {
  std::vector<pollfd> p(fds_.size());  // small (one per endpoint)
  for (std::size_t i = 0; i < fds_.size(); ++i) p[i] = pollfd{fds_[i], POLLIN, 0};
  const int n = ::poll(p.data(), p.size(), static_cast<int>(timeout.count()));
  if (n <= 0) return false;
  for (std::size_t k = 0; k < fds_.size(); ++k) {
    const std::size_t i = (next_ + k) % fds_.size();
    if ((p[i].revents & POLLIN) == 0) continue;
    next_ = i + 1;
    buffer->resize(buffer->capacity() > 0 ? buffer->capacity() : 65536);
    const ssize_t got = ::recv(fds_[i], buffer->data(), buffer->size(), MSG_TRUNC);
    if (got < 0) return false;
    *truncated = static_cast<std::size_t>(got) > buffer->size();
    buffer->resize(std::min(buffer->size(), static_cast<std::size_t>(got)));
    *endpoint = i;
    return true;
  }
  return false;
}

UdpSender::UdpSender(const UdpEndpoint& to, int ttl, const std::string& interface) {
  in_addr a{};
  if (!ToAddress(to.host, &a)) throw IoError("udp " + to.ToString() + ": not a dotted IPv4 address");
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) Throw("udp " + to.ToString() + ": socket");
  if (IsMulticast(a)) {
    const unsigned char t = static_cast<unsigned char>(ttl);
    (void)::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_TTL, &t, sizeof t);
    in_addr ifaddr{};
    if (ToAddress(interface, &ifaddr)) (void)::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_IF, &ifaddr, sizeof ifaddr);
  }
  sockaddr_in sa{};
  sa.sin_family = AF_INET;
  sa.sin_port = htons(static_cast<std::uint16_t>(to.port));
  sa.sin_addr = a;
  address_.resize(sizeof sa);
  std::memcpy(address_.data(), &sa, sizeof sa);
}

UdpSender::~UdpSender() {
  if (fd_ >= 0) ::close(fd_);
}

bool UdpSender::Send(std::span<const std::uint8_t> datagram) {
  const ssize_t n = ::sendto(fd_, datagram.data(), datagram.size(), 0, reinterpret_cast<const sockaddr*>(address_.data()),
                             static_cast<socklen_t>(address_.size()));
  return n == static_cast<ssize_t>(datagram.size());
}

}  // namespace ssrbias::io
