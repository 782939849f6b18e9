// libFuzzer harness: the fuzz input is sent as raw bytes to the real HTTP server (web/, on
// libmicrohttpd, over loopback TCP) in front of a real state directory; the server must stay
// alive and keep answering: after every input a health request on a new connection must get
// its 200 within 5 s. A crash anywhere in the server's threads ends this process, which is what
// libFuzzer reports. (An input may open an event stream, which legitimately stays open: the
// harness reads its answer until 30 ms pass without a byte and allows two streams at once.)
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <string>

#include "server.hpp"

namespace {

std::unique_ptr<settler::web::WebServer> server;
int port = 0;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  namespace fs = std::filesystem;
  const fs::path state =
      fs::temp_directory_path() / ("settler-fuzz-http-" + std::to_string(getpid()));
  fs::remove_all(state);
  settler::web::WebOptions o;
  o.state = state;
  o.port = 0;
  o.max_body_bytes = 64 * 1024;
  o.max_sweep_jobs = 4;
  o.limits.header_timeout_ms = 2000;  // inputs are half-closed, so only a loaded machine waits
  o.limits.idle_timeout_s = 2;
  o.limits.max_streams = 2;
  o.limits.max_connections = 2000;
  o.limits.max_connections_per_client = 2000;
  server = std::make_unique<settler::web::WebServer>(o);
  server->start();
  port = server->port();
  static fs::path to_remove = state;
  std::atexit([] {
    server->stop();
    server.reset();
    fs::remove_all(to_remove);
  });
  return 0;
}

namespace {

// Closed with a reset, not a FIN: two connections an input at ~500 inputs/s would otherwise
// leave tens of thousands of client sockets in TIME_WAIT and run out of ephemeral ports (which
// looked like a server that stopped answering).
int connect_to_server() {
  // A refused or failed connect is retried for 5 s (a loaded machine, a full accept queue):
  // only a server that accepts nothing for that long is reported.
  int err = 0;
  for (int attempt = 0; attempt < 500; ++attempt) {
    const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
    const linger reset{1, 0};
    ::setsockopt(fd, SOL_SOCKET, SO_LINGER, &reset, sizeof reset);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(std::uint16_t(port));
    inet_pton(AF_INET, "127.0.0.1", &to.sin_addr);
    if (::connect(fd, reinterpret_cast<sockaddr*>(&to), sizeof to) == 0) return fd;
    err = errno;
    ::close(fd);
    ::usleep(10000);
  }
  std::fprintf(stderr, "the server accepts no connection for 5 s: %s\n", std::strerror(err));
  std::abort();
}

void send_all(int fd, const void* data, std::size_t size) {
  std::size_t sent = 0;
  while (sent < size) {
    const ssize_t n = ::send(fd, static_cast<const char*>(data) + sent, size - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    sent += std::size_t(n);
  }
}

// How the last read_for ended: "closed" (the server's FIN), an errno name, or "timeout".
std::string last_end;

// What arrives until the server closes or `ms` pass without a byte. A signal is not the end:
// libFuzzer's timeout timer (SIGALRM) interrupts poll, and an EINTR taken for silence looked
// like a server that did not answer (the failed health checks of two runs).
std::string read_for(int fd, int ms) {
  std::string out;
  char buf[65536];
  auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          deadline - std::chrono::steady_clock::now())
                          .count();
    pollfd p{fd, POLLIN, 0};
    const int ready = left > 0 ? ::poll(&p, 1, int(left)) : 0;
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) {
      last_end = ready == 0 ? "timeout" : std::strerror(errno);
      break;
    }
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      last_end = n == 0 ? "closed" : std::strerror(errno);
      break;
    }
    out.append(buf, std::size_t(n));
    deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(ms);
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const int fd = connect_to_server();
  send_all(fd, data, size);
  ::shutdown(fd, SHUT_WR);
  read_for(fd, 30);  // the answer itself is not checked: an event stream never ends
  ::close(fd);
  const auto t0 = std::chrono::steady_clock::now();
  const int h = connect_to_server();
  const std::string req = "GET /api/v1/health HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n";
  send_all(h, req.data(), req.size());
  const std::string answer = read_for(h, 5000);
  ::close(h);
  const double waited_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  if (answer.rfind("HTTP/1.1 200", 0) != 0) {
    // Say how it ended and whether it is lasting (ten more tries) before reporting.
    const std::string how = last_end;
    int later = 0;
    std::string health;
    for (int i = 0; i < 10; ++i) {
      const int k = connect_to_server();
      send_all(k, req.data(), req.size());
      health = read_for(k, 5000);
      later += health.rfind("HTTP/1.1 200", 0) == 0;
      ::close(k);
    }
    std::fprintf(stderr,
                 "the health check got no 200 after this input: '%s' (%s after %.0f ms; %d of 10 "
                 "later tries did; the last: %s)\n",
                 answer.c_str(), how.c_str(), waited_ms, later, health.c_str());
    std::abort();
  }
  return 0;
}
