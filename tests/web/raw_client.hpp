// A raw TCP client for the HTTP hardening tests: it sends exactly the bytes a test writes
// (malformed framing, invalid UTF-8, a head sent a byte at a time) from a chosen loopback
// source address, which no HTTP client library would do.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace settler::test {

class RawConnection {
 public:
  // Connects to 127.0.0.1:port from `source` (any 127.x.y.z address is this machine).
  RawConnection(int port, const std::string& source = "127.0.0.1") {
    fd_ = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd_ < 0) throw std::runtime_error("socket");
    sockaddr_in from{};
    from.sin_family = AF_INET;
    inet_pton(AF_INET, source.c_str(), &from.sin_addr);
    if (::bind(fd_, reinterpret_cast<sockaddr*>(&from), sizeof from) != 0)
      throw std::runtime_error("bind " + source);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(uint16_t(port));
    inet_pton(AF_INET, "127.0.0.1", &to.sin_addr);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&to), sizeof to) != 0)
      throw std::runtime_error("connect");
    int one = 1;
    ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  }
  ~RawConnection() { close(); }
  RawConnection(const RawConnection&) = delete;
  RawConnection& operator=(const RawConnection&) = delete;
  RawConnection(RawConnection&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }

  bool send(const std::string& bytes) {
    return ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL) == ssize_t(bytes.size());
  }

  // Whatever arrives until the peer closes, `until` appears, or `timeout_ms` passes.
  std::string read(int timeout_ms, const std::string& until = "") {
    std::string out;
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    while (true) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                            end - std::chrono::steady_clock::now())
                            .count();
      if (left <= 0) break;
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, int(left)) <= 0) break;
      char buf[4096];
      const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) {
        closed_ = true;
        break;
      }
      out.append(buf, std::size_t(n));
      if (!until.empty() && out.find(until) != std::string::npos) break;
    }
    return out;
  }

  // Reads until the peer closes or `timeout_ms` passes, keeping only the count of bytes (and the
  // first `keep` of them): for large responses.
  std::uint64_t drain(int timeout_ms, std::string* head = nullptr, std::size_t keep = 512) {
    std::uint64_t total = 0;
    const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
    std::vector<char> buf(1 << 16);
    while (std::chrono::steady_clock::now() < end) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 1000) <= 0) continue;
      const ssize_t n = ::recv(fd_, buf.data(), buf.size(), 0);
      if (n <= 0) break;
      if (head && head->size() < keep)
        head->append(buf.data(), std::min<std::size_t>(std::size_t(n), keep - head->size()));
      total += std::uint64_t(n);
    }
    return total;
  }

  // The status code of a response read from the connection (0 if none came).
  int status(int timeout_ms = 3000) {
    last_ = read(timeout_ms, "\r\n\r\n");
    if (last_.rfind("HTTP/1.", 0) != 0 || last_.size() < 12) return 0;
    return std::stoi(last_.substr(9, 3));
  }
  const std::string& last() const { return last_; }

  // True when the server has closed the connection (reading returns end of stream).
  bool closed_by_peer(int timeout_ms) {
    read(timeout_ms);
    return closed_;
  }

  // True when the server has closed the connection by now (no waiting).
  bool closed_now() {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, 0) <= 0) return false;
    char c;
    return ::recv(fd_, &c, 1, MSG_PEEK | MSG_DONTWAIT) <= 0;
  }

  void close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_ = -1;
  bool closed_ = false;
  std::string last_;
};

// One whole request and its status, on a fresh connection.
inline int status_of(int port, const std::string& request, std::string* response = nullptr) {
  RawConnection c(port);
  c.send(request);
  const int s = c.status();
  if (response) *response = c.last() + c.read(500);
  return s;
}

// The body of a GET (Connection: close), read to the end.
inline std::string body_of_get(int port, const std::string& target) {
  RawConnection c(port);
  c.send("GET " + target + " HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  const std::string all = c.read(3000);
  const auto at = all.find("\r\n\r\n");
  return at == std::string::npos ? "" : all.substr(at + 4);
}

// Polls `ok` every 20 ms for up to `timeout_ms`; true once it holds.
template <class F>
bool wait_for_condition(F ok, int timeout_ms) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeout_ms);
  while (std::chrono::steady_clock::now() < end) {
    if (ok()) return true;
    ::usleep(20000);
  }
  return ok();
}

// How many status lines ("HTTP/1.x NNN") `text` holds at the start of a line.
inline int status_lines(const std::string& text) {
  int n = 0;
  for (std::size_t at = 0; (at = text.find("HTTP/1.", at)) != std::string::npos; ++at)
    if ((at == 0 || text[at - 1] == '\n') && at + 12 <= text.size() && text[at + 8] == ' ' &&
        std::isdigit(static_cast<unsigned char>(text[at + 9])))
      ++n;
  return n;
}

// How often `what` occurs in `text`.
inline int count_of(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace settler::test
