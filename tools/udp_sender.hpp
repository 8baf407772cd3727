#pragma once
// Datagrams to one address: the MAVLink stream's only way out. It sends and listens on
// nothing (the socket is never bound by us and never read).

#include <string>

namespace tunnelsim::cli {

class UdpSender {
 public:
  /// "HOST:PORT", HOST an IPv4 address (127.0.0.1 by default elsewhere); throws UsageError
  /// for anything else, std::runtime_error when no socket can be had.
  explicit UdpSender(const std::string& address);
  ~UdpSender();
  UdpSender(const UdpSender&) = delete;
  UdpSender& operator=(const UdpSender&) = delete;
  /// One datagram; throws std::runtime_error with the system's reason when it cannot go.
  void send(const std::string& datagram);

 private:
  int socket_ = -1;
  std::string address_;
  unsigned char to_[16] = {};  // the sockaddr_in
};

}  // namespace tunnelsim::cli
