// The server's front door: it owns the listening socket, waits for each connection's request
// head on one poll loop (reading it with MSG_PEEK, so the bytes stay in the socket), and only a
// head that passes the strict reader (request_head.hpp) and the application's screen is handed to
// libmicrohttpd (MHD_add_connection), which then reads it again from the socket and serves it.
// A refusal is answered here at once, from the head alone (a 413 by Content-Length, a 401 or an
// obs-fold never waits for a body), with one status line, and the socket drained a moment
// before it is closed so the client reads the answer.
// Connections waiting for their head are capped in total and per client address; when a cap is
// reached the oldest of them is closed to make room, and a head that has arrived is read before
// newer connections are accepted, so sockets that reconnect whenever they are closed cannot keep
// a client off (issue 38, 4).
#pragma once

#include "http.hpp"
#include "request_head.hpp"

#include <sys/socket.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace settler::web {

struct DoorLimits {
  HeadLimits head;
  unsigned max_waiting = 4096;            // connections waiting for a head, in total
  unsigned max_waiting_per_client = 256;  // ... per remote address
  unsigned max_served = 256;              // requests handed on and not yet closed: past it 503
  unsigned max_served_per_client = 32;
  unsigned header_timeout_ms = 10000;  // a head within this of the connection, else closed
};

// The screen's verdict on a whole head: nothing (hand it on) or the answer to send instead.
struct Refusal {
  HttpError error;
  Fields headers;  // extra answer headers (Allow for a 405)
};

class FrontDoor {
 public:
  using Screen = std::function<std::optional<Refusal>(HttpRequest&)>;
  // Takes the socket (with its peer's address); false when it could not (the socket is closed).
  using HandOff = std::function<bool(int fd, const sockaddr* addr, socklen_t len)>;

  FrontDoor(DoorLimits limits, Screen screen, HandOff hand_off);
  ~FrontDoor();
  FrontDoor(const FrontDoor&) = delete;
  FrontDoor& operator=(const FrontDoor&) = delete;

  // Listens on host:port (port 0: any free one) and starts the loop; throws std::runtime_error
  // naming host:port if it cannot.
  void start(const std::string& host, int port);
  void stop();
  int port() const { return port_; }

  // A handed-on connection from `client` is closed (called from the HTTP library's threads).
  void served_closed(const std::string& client);

  struct Counts {
    unsigned waiting = 0, served = 0;
    std::uint64_t closed_for_slow_heads = 0;  // heads past the deadline
    std::uint64_t closed_for_room = 0;        // waiting connections closed for a newer one
    std::uint64_t refused_heads = 0;          // answered here with an error
  };
  Counts counts() const;

 private:
  using Clock = std::chrono::steady_clock;
  struct Waiting {
    int fd = -1;
    sockaddr_storage addr{};
    socklen_t len = 0;
    std::string client;
    Clock::time_point since;
  };
  struct Closing {
    int fd = -1;
    Clock::time_point until;
    std::size_t discarded = 0;
  };

  void run();
  void accept_new();
  bool make_room(const std::string& client);
  void read_head(std::size_t i, short events);
  void answer_and_close(int fd, const Refusal& r, bool head_only);
  void drain(std::size_t i);
  void close_overdue();
  void drop_waiting(std::size_t i);

  DoorLimits limits_;
  Screen screen_;
  HandOff hand_off_;
  int listen_fd_ = -1, wake_fd_ = -1, port_ = 0;
  std::atomic<bool> stopping_{false};
  std::thread loop_;
  std::vector<Waiting> waiting_;  // the loop thread's alone
  std::vector<Closing> closing_;
  Clock::time_point accept_paused_until_{};

  mutable std::mutex m_;  // guards what follows
  std::map<std::string, unsigned> served_by_client_;
  unsigned served_ = 0;
  Counts counts_;
};

// The text form of an IPv4 or IPv6 address ("" for another family).
std::string address_text(const sockaddr* a);

// Raises this process's soft limit on open descriptors to its hard limit (idle connections hold
// one each; 1 024, the usual soft limit, is too few for the caps above) and returns it.
unsigned raise_descriptor_limit();

}  // namespace settler::web
