#include "tools/udp_sender.hpp"

#include <arpa/inet.h>
#include <fmt/format.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "tools/cli.hpp"

namespace tunnelsim::cli {

UdpSender::UdpSender(const std::string& address) : address_(address) {
  static_assert(sizeof(sockaddr_in) <= sizeof to_);
  const size_t colon = address.rfind(':');
  sockaddr_in to{};
  to.sin_family = AF_INET;
  int port = 0;
  const bool parsed = colon != std::string::npos && inet_pton(AF_INET, address.substr(0, colon).c_str(), &to.sin_addr) == 1 &&
                      std::sscanf(address.c_str() + colon + 1, "%d", &port) == 1 && port > 0 && port < 65536 &&
                      address.substr(colon + 1) == std::to_string(port);
  if (!parsed) throw UsageError(fmt::format("'{}': expected an IPv4 address and a port, as 127.0.0.1:14550", address));
  to.sin_port = htons(uint16_t(port));
  std::memcpy(to_, &to, sizeof to);
  socket_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (socket_ < 0) throw std::runtime_error(fmt::format("cannot open a UDP socket: {}", std::strerror(errno)));
}

UdpSender::~UdpSender() {
  if (socket_ >= 0) ::close(socket_);
}

void UdpSender::send(const std::string& datagram) {
  const ssize_t sent = ::sendto(socket_, datagram.data(), datagram.size(), 0, reinterpret_cast<const sockaddr*>(to_), sizeof(sockaddr_in));
  if (sent != ssize_t(datagram.size())) throw std::runtime_error(fmt::format("{}: cannot send: {}", address_, std::strerror(errno)));
}

}  // namespace tunnelsim::cli
