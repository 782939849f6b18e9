// The front door's loop (see front_door.hpp). A head is peeked, never consumed, so the library
// it is handed to reads the very bytes that were checked; SO_RCVLOWAT keeps poll() from
// reporting a socket whose unread head has not grown since the last peek, which would spin.
#include "front_door.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <microhttpd.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include <fmt/format.h>

namespace settler::web {

namespace {

constexpr auto kDrainFor = std::chrono::seconds(2);  // a refused client's bytes read and dropped
constexpr std::size_t kDrainBytes = 4 << 20;         // ... up to this many
constexpr std::size_t kMaxClosing = 256;

void set_low_water(int fd, int bytes) {
  ::setsockopt(fd, SOL_SOCKET, SO_RCVLOWAT, &bytes, sizeof bytes);
}

}  // namespace

std::string address_text(const sockaddr* a) {
  char text[INET6_ADDRSTRLEN] = {};
  if (!a) return "";
  if (a->sa_family == AF_INET)
    inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in*>(a)->sin_addr, text, sizeof text);
  else if (a->sa_family == AF_INET6)
    inet_ntop(AF_INET6, &reinterpret_cast<const sockaddr_in6*>(a)->sin6_addr, text, sizeof text);
  return text;
}

unsigned raise_descriptor_limit() {
  rlimit r{};
  if (::getrlimit(RLIMIT_NOFILE, &r) != 0) return 1024;
  if (r.rlim_cur < r.rlim_max) {
    const rlim_t was = r.rlim_cur;
    r.rlim_cur = r.rlim_max;
    if (::setrlimit(RLIMIT_NOFILE, &r) != 0) r.rlim_cur = was;
  }
  return unsigned(std::min<rlim_t>(r.rlim_cur, 1u << 30));
}

FrontDoor::FrontDoor(DoorLimits limits, Screen screen, HandOff hand_off)
    : limits_(limits), screen_(std::move(screen)), hand_off_(std::move(hand_off)) {}

FrontDoor::~FrontDoor() {
  stop();
}

void FrontDoor::start(const std::string& host, int port) {
  sockaddr_storage addr{};
  socklen_t len = 0;
  auto* v4 = reinterpret_cast<sockaddr_in*>(&addr);
  auto* v6 = reinterpret_cast<sockaddr_in6*>(&addr);
  if (inet_pton(AF_INET, host.c_str(), &v4->sin_addr) == 1) {
    v4->sin_family = AF_INET;
    v4->sin_port = htons(uint16_t(port));
    len = sizeof *v4;
  } else if (inet_pton(AF_INET6, host.c_str(), &v6->sin6_addr) == 1) {
    v6->sin6_family = AF_INET6;
    v6->sin6_port = htons(uint16_t(port));
    len = sizeof *v6;
  } else {
    throw std::runtime_error(fmt::format("cannot listen on {}:{} (not an IP address)", host, port));
  }
  const int fd = ::socket(addr.ss_family, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  const int one = 1;
  if (fd >= 0) ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  // An IPv6 address is that address only, as before the door (not IPv4 as well).
  if (fd >= 0 && addr.ss_family == AF_INET6)
    ::setsockopt(fd, IPPROTO_IPV6, IPV6_V6ONLY, &one, sizeof one);
  if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&addr), len) != 0 ||
      ::listen(fd, 1024) != 0) {
    const int err = errno;
    if (fd >= 0) ::close(fd);
    throw std::runtime_error(fmt::format("cannot listen on {}:{} ({}; in use? another --port)",
                                         host, port, std::strerror(err)));
  }
  sockaddr_storage bound{};
  socklen_t blen = sizeof bound;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &blen);
  port_ = ntohs(bound.ss_family == AF_INET ? reinterpret_cast<sockaddr_in*>(&bound)->sin_port
                                           : reinterpret_cast<sockaddr_in6*>(&bound)->sin6_port);
  listen_fd_ = fd;
  wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  // Waiting connections stay clear of the descriptor limit: the served ones, the job files and
  // the store need theirs too.
  const unsigned descriptors = raise_descriptor_limit();
  const unsigned others = limits_.max_served + unsigned(kMaxClosing) + 512;
  limits_.max_waiting = std::max(
      16u, std::min(limits_.max_waiting, descriptors > others ? descriptors - others : 16u));
  stopping_ = false;
  loop_ = std::thread([this] { run(); });
}

void FrontDoor::stop() {
  if (listen_fd_ < 0) return;
  stopping_ = true;
  const std::uint64_t one = 1;
  if (::write(wake_fd_, &one, sizeof one) < 0) {
  }
  if (loop_.joinable()) loop_.join();
  for (auto& w : waiting_) ::close(w.fd);
  for (auto& c : closing_) ::close(c.fd);
  waiting_.clear();
  closing_.clear();
  ::close(listen_fd_);
  ::close(wake_fd_);
  listen_fd_ = wake_fd_ = -1;
}

void FrontDoor::served_closed(const std::string& client) {
  std::lock_guard lock(m_);
  if (served_ > 0) --served_;
  if (const auto it = served_by_client_.find(client); it != served_by_client_.end())
    if (--it->second == 0) served_by_client_.erase(it);
}

FrontDoor::Counts FrontDoor::counts() const {
  std::lock_guard lock(m_);
  Counts c = counts_;
  c.served = served_;
  return c;
}

void FrontDoor::run() {
  std::vector<pollfd> fds;
  while (!stopping_) {
    const auto now = Clock::now();
    fds.clear();
    fds.push_back({wake_fd_, POLLIN, 0});
    fds.push_back({now < accept_paused_until_ ? -1 : listen_fd_, POLLIN, 0});
    for (const auto& w : waiting_) fds.push_back({w.fd, POLLIN | POLLRDHUP, 0});
    for (const auto& c : closing_) fds.push_back({c.fd, POLLIN | POLLRDHUP, 0});
    if (::poll(fds.data(), fds.size(), 100) < 0 && errno != EINTR) break;
    if (stopping_) break;
    // Heads first: a head that has arrived is read before a newer connection can make room.
    const std::size_t nw = waiting_.size(), nc = closing_.size();
    for (std::size_t i = 0; i < nw; ++i)
      if (fds[2 + i].revents) read_head(i, fds[2 + i].revents);
    for (std::size_t i = 0; i < nc; ++i)
      if (fds[2 + nw + i].revents) drain(i);
    std::erase_if(waiting_, [](const Waiting& w) { return w.fd < 0; });
    std::erase_if(closing_, [](const Closing& c) { return c.fd < 0; });
    if (fds[1].revents) accept_new();
    close_overdue();
    std::lock_guard lock(m_);
    counts_.waiting = unsigned(waiting_.size());
  }
}

void FrontDoor::accept_new() {
  for (int k = 0; k < 256; ++k) {
    Waiting w;
    w.len = sizeof w.addr;
    const int fd = ::accept4(listen_fd_, reinterpret_cast<sockaddr*>(&w.addr), &w.len,
                             SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) {
      if (errno == EINTR || errno == ECONNABORTED) continue;
      if ((errno == EMFILE || errno == ENFILE) && make_room(""))
        continue;  // an idle connection gave its descriptor
      if (errno != EAGAIN && errno != EWOULDBLOCK)
        accept_paused_until_ = Clock::now() + std::chrono::milliseconds(100);
      return;
    }
    w.fd = fd;
    w.client = address_text(reinterpret_cast<sockaddr*>(&w.addr));
    w.since = Clock::now();
    const auto from_client = std::size_t(std::count_if(
        waiting_.begin(), waiting_.end(), [&](const Waiting& x) { return x.client == w.client; }));
    if (from_client >= limits_.max_waiting_per_client) make_room(w.client);
    if (waiting_.size() >= limits_.max_waiting) make_room("");
    waiting_.push_back(std::move(w));
    // Its head may be there already (a client sends it with the connection): read at once, so
    // that it is served before any newer connection can make room.
    read_head(waiting_.size() - 1, 0);
    if (waiting_.back().fd < 0) waiting_.pop_back();
  }
}

// Closes the oldest connection still waiting for its head (of `client`, or of anyone for "").
// The oldest, not the one that has sent least: a connection just accepted has sent nothing yet,
// and its head may be on its way (found by review). False when there was none.
bool FrontDoor::make_room(const std::string& client) {
  std::size_t best = waiting_.size();
  for (std::size_t i = 0; i < waiting_.size(); ++i) {
    const Waiting& w = waiting_[i];
    if (w.fd < 0 || (!client.empty() && w.client != client)) continue;
    if (best == waiting_.size()) {
      best = i;
      continue;
    }
    if (w.since < waiting_[best].since) best = i;
  }
  if (best == waiting_.size()) return false;
  ::close(waiting_[best].fd);
  waiting_.erase(waiting_.begin() + std::ptrdiff_t(best));
  std::lock_guard lock(m_);
  ++counts_.closed_for_room;
  return true;
}

void FrontDoor::drop_waiting(std::size_t i) {
  ::close(waiting_[i].fd);
  waiting_[i].fd = -1;
}

void FrontDoor::read_head(std::size_t i, short events) {
  Waiting& w = waiting_[i];
  thread_local std::string buf;
  buf.resize(limits_.head.max_head_bytes + 8);
  const ssize_t n = ::recv(w.fd, buf.data(), buf.size(), MSG_PEEK | MSG_DONTWAIT);
  if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) return;
  if (n <= 0) return drop_waiting(i);  // closed (or failed) before a whole head
  HeadRead head = read_request_head(std::string_view(buf.data(), std::size_t(n)), limits_.head);
  if (head.status == HeadRead::kIncomplete) {
    // The client's end closed (or failed) before a whole head: nothing more can come.
    if (events & (POLLRDHUP | POLLHUP | POLLERR)) return drop_waiting(i);
    set_low_water(w.fd, int(n) + 1);  // readable again only once more bytes have come
    return;
  }
  const int fd = w.fd;
  w.fd = -1;  // leaves the waiting list, one way or the other
  set_low_water(fd, 1);
  if (head.status == HeadRead::kRefused) return answer_and_close(fd, {*head.error, {}}, false);
  HttpRequest& r = head.request;
  r.client = w.client;
  std::optional<Refusal> no;
  try {
    no = screen_(r);
  } catch (const std::exception& e) {
    no = Refusal{HttpError(500, std::string("internal error: ") + e.what()), {}};
  }
  if (no) return answer_and_close(fd, *no, r.method == "HEAD");
  std::optional<HttpError> full;
  {
    std::lock_guard lock(m_);
    unsigned& mine = served_by_client_[r.client];
    if (served_ >= limits_.max_served || mine >= limits_.max_served_per_client) {
      full = HttpError(
          503, fmt::format("{} requests are being served{}, the most this server "
                           "takes: try again later",
                           mine >= limits_.max_served_per_client ? mine : served_,
                           mine >= limits_.max_served_per_client ? " for this address" : ""));
      if (mine == 0) served_by_client_.erase(r.client);
    } else {
      ++mine, ++served_;
    }
  }
  if (full) return answer_and_close(fd, {*full, {}}, r.method == "HEAD");
  if (!hand_off_(fd, reinterpret_cast<sockaddr*>(&w.addr), w.len)) served_closed(r.client);
}

void FrontDoor::answer_and_close(int fd, const Refusal& r, bool head_only) {
  const std::string body = error_body(r.error.what(), r.error.field);
  const char* reason = MHD_get_reason_phrase_for(unsigned(r.error.status));
  std::string text = fmt::format(
      "HTTP/1.1 {} {}\r\nContent-Type: application/json\r\nContent-Length: {}\r\n"
      "Connection: close\r\n",
      r.error.status, reason && *reason ? reason : "Error", body.size());
  if (r.error.status == 401) text += "WWW-Authenticate: Bearer\r\n";
  if (r.error.status == 503) text += "Retry-After: 5\r\n";
  for (const auto& [k, v] : r.headers) text += k + ": " + v + "\r\n";
  text += "\r\n";
  if (!head_only) text += body;
  if (::send(fd, text.data(), text.size(), MSG_NOSIGNAL | MSG_DONTWAIT) < 0) {
  }
  ::shutdown(fd, SHUT_WR);
  {
    std::lock_guard lock(m_);
    ++counts_.refused_heads;
  }
  if (closing_.size() >= kMaxClosing) {
    ::close(closing_.front().fd);
    closing_.erase(closing_.begin());
  }
  closing_.push_back({fd, Clock::now() + kDrainFor, 0});
}

// A refused client's bytes are read and dropped for a moment: closing a socket with unread
// bytes sends a reset, which can destroy the answer before the client has read it.
void FrontDoor::drain(std::size_t i) {
  Closing& c = closing_[i];
  char buf[16 * 1024];
  for (;;) {
    const ssize_t n = ::recv(c.fd, buf, sizeof buf, MSG_DONTWAIT);
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
    if (n < 0 && errno == EINTR) continue;
    c.discarded += n > 0 ? std::size_t(n) : 0;
    if (n <= 0 || c.discarded > kDrainBytes) {
      ::close(c.fd);
      c.fd = -1;
      return;
    }
  }
}

void FrontDoor::close_overdue() {
  const auto now = Clock::now();
  const auto deadline = std::chrono::milliseconds(limits_.header_timeout_ms);
  std::uint64_t slow = 0;
  for (auto& w : waiting_)
    if (now - w.since > deadline) ::close(w.fd), w.fd = -1, ++slow;
  for (auto& c : closing_)
    if (now > c.until) ::close(c.fd), c.fd = -1;
  std::erase_if(waiting_, [](const Waiting& w) { return w.fd < 0; });
  std::erase_if(closing_, [](const Closing& c) { return c.fd < 0; });
  std::lock_guard lock(m_);
  counts_.closed_for_slow_heads += slow;
}

}  // namespace settler::web
