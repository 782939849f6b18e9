// The HTTP layer over libmicrohttpd (see http.hpp). The front door refuses malformed heads
// (request_head.cpp); what the screen below refuses, from the head, before any handler runs:
//   400  invalid UTF-8 (or a NUL, %00 included) in the path, the query or a header
//   413  a body over the limit by its Content-Length (or, chunked, as it arrives)
//   414  a path longer than max_path_bytes
//   415  a request body that is not JSON
//   405  a method the path has no route for (with Allow); 401 and the like from the head check
// and a path no route matches goes to the not-found handler (or a JSON 404).
#include "http.hpp"

#include "front_door.hpp"
#include "request_head.hpp"
#include "route_pattern.hpp"

#include <arpa/inet.h>
#include <microhttpd.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace settler::web {

using Clock = std::chrono::steady_clock;

namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  for (auto& c : out) c = char(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string find(const Fields& f, std::string_view name) {
  for (const auto& [k, v] : f)
    if (k == name) return v;
  return "";
}

bool has(const Fields& f, std::string_view name) {
  return std::any_of(f.begin(), f.end(), [&](const auto& kv) { return kv.first == name; });
}

}  // namespace

bool HttpRequest::has_header(std::string_view name) const {
  return has(headers, lower(name));
}
std::string HttpRequest::header(std::string_view name) const {
  return find(headers, lower(name));
}
bool HttpRequest::has_param(std::string_view name) const {
  return has(query, name);
}
std::string HttpRequest::param(std::string_view name) const {
  return find(query, name);
}

bool valid_utf8(std::string_view s) {
  std::size_t i = 0;
  const std::size_t n = s.size();
  while (i < n) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      ++i;
      continue;
    }
    int more;
    std::uint32_t cp;
    if (c >= 0xC2 && c <= 0xDF)
      more = 1, cp = c & 0x1F;
    else if (c >= 0xE0 && c <= 0xEF)
      more = 2, cp = c & 0x0F;
    else if (c >= 0xF0 && c <= 0xF4)
      more = 3, cp = c & 0x07;
    else
      return false;  // continuation byte first, overlong C0/C1, or past F4
    for (int k = 1; k <= more; ++k) {
      if (i + k >= n) return false;
      const auto d = static_cast<unsigned char>(s[i + k]);
      if ((d & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (d & 0x3F);
    }
    if ((more == 2 && cp < 0x800) || (more == 3 && cp < 0x10000)) return false;  // overlong
    if (cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += std::size_t(more) + 1;
  }
  return true;
}

bool equal_in_constant_time(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

std::string error_body(const std::string& message, const std::string& field) {
  nlohmann::json j = {{"error", message}};
  if (!field.empty()) j["field"] = field;
  return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

// ---------------------------------------------------------------------------------------------

namespace {

struct Route {
  std::string method;
  RoutePattern pattern;
  HttpHandler handler;
};

// One event stream: the MHD reader takes `pending`; the pump fills it from `source`.
struct Stream {
  std::mutex m;
  std::string pending;
  bool ended = false, suspended = false, closed = false;
  MHD_Connection* connection = nullptr;
  StreamSource source;
};

// One request while its body arrives.
struct Pending {
  HttpRequest request;
  const Route* route = nullptr;
  std::optional<Refusal> refused;          // answered at the last call, body discarded
  Clock::time_point since = Clock::now();  // the head's arrival, for the body's deadline
};

}  // namespace

struct HttpServer::Impl {
  HttpLimits limits;
  std::vector<Route> routes;
  HttpHandler not_found;
  HttpServer::ErrorMapper map_error;
  HttpServer::HeadCheck head_check;
  MHD_Daemon* daemon = nullptr;
  std::unique_ptr<FrontDoor> door;

  mutable std::mutex m;  // guards streams
  std::vector<std::shared_ptr<Stream>> streams;

  std::atomic<bool> stopping{false};
  std::thread pump;
  std::condition_variable wake;

  void run_pump();
  std::optional<Refusal> screen(HttpRequest& r, const Route** route) const;
  void check(const HttpRequest& r, const Route* route) const;
  MHD_Result answer(MHD_Connection* c, HttpResponse res);
};

namespace {

// The front door counts the requests it handed on per address. Its slot is given back as soon
// as a whole answer is queued (a stream's or a file's when it completes): libmicrohttpd closes
// the connection after the client's own close, by which time a client that reconnects at once
// is at the door again, and 32 parallel clients from one address got 503s from a count that
// lagged behind (found with wrk).
struct Served {
  std::string client;
  FrontDoor* door = nullptr;
  bool released = false;  // (every callback of a connection runs on its own loop thread)
};

Served* served_of(MHD_Connection* c) {
  const MHD_ConnectionInfo* i = MHD_get_connection_info(c, MHD_CONNECTION_INFO_SOCKET_CONTEXT);
  return i ? static_cast<Served*>(i->socket_context) : nullptr;
}

void release(Served* s) {
  if (!s || s->released) return;
  s->released = true;
  if (s->door) s->door->served_closed(s->client);
}

// Every answer closes its connection, so that every request comes through the front door.
MHD_Result queue(MHD_Connection* c, int status, MHD_Response* r) {
  MHD_add_response_header(r, "Connection", "close");
  const MHD_Result ok = MHD_queue_response(c, unsigned(status), r);
  MHD_destroy_response(r);
  return ok;
}

MHD_Result send(MHD_Connection* c, int status, const std::string& body, const std::string& type,
                const Fields& headers = {}) {
  MHD_Response* r = MHD_create_response_from_buffer(body.size(), const_cast<char*>(body.data()),
                                                    MHD_RESPMEM_MUST_COPY);
  if (!r) return MHD_NO;
  MHD_add_response_header(r, "Content-Type", type.c_str());
  for (const auto& [k, v] : headers) MHD_add_response_header(r, k.c_str(), v.c_str());
  release(served_of(c));  // a whole answer in memory: the slot is free
  return queue(c, status, r);
}

MHD_Result send_error(MHD_Connection* c, const HttpError& e, Fields h = {}) {
  if (e.status == 401) h.push_back({"WWW-Authenticate", "Bearer"});
  if (e.status == 503) h.push_back({"Retry-After", "5"});
  return send(c, e.status, error_body(e.what(), e.field), "application/json", h);
}

MHD_Result collect(void* cls, MHD_ValueKind, const char* key, size_t key_size, const char* value,
                   size_t value_size) {
  auto* f = static_cast<Fields*>(cls);
  f->emplace_back(std::string(key, key_size), value ? std::string(value, value_size) : "");
  return MHD_YES;
}

ssize_t read_stream(void* cls, uint64_t, char* buf, size_t max) {
  auto& s = **static_cast<std::shared_ptr<Stream>*>(cls);
  std::lock_guard lock(s.m);
  if (!s.pending.empty()) {
    const std::size_t n = std::min(max, s.pending.size());
    std::memcpy(buf, s.pending.data(), n);
    s.pending.erase(0, n);
    return ssize_t(n);
  }
  if (s.ended) return MHD_CONTENT_READER_END_OF_STREAM;
  // Nothing to send: park the connection until the pump has more (resumed under the same lock,
  // so the wake-up cannot be lost).
  s.suspended = true;
  MHD_suspend_connection(s.connection);
  return 0;
}

void free_stream(void* cls) {
  auto* p = static_cast<std::shared_ptr<Stream>*>(cls);
  {
    std::lock_guard lock((*p)->m);
    (*p)->closed = true;
    (*p)->connection = nullptr;
  }
  delete p;
}

std::string client_of(MHD_Connection* c) {
  const MHD_ConnectionInfo* i = MHD_get_connection_info(c, MHD_CONNECTION_INFO_CLIENT_ADDRESS);
  return i ? address_text(i->client_addr) : "";
}

void on_connection(void* cls, MHD_Connection* c, void** socket_context,
                   MHD_ConnectionNotificationCode code) {
  auto& impl = *static_cast<HttpServer::Impl*>(cls);
  try {  // (no exception may cross into libmicrohttpd)
    if (code == MHD_CONNECTION_NOTIFY_STARTED) {
      *socket_context = new Served{client_of(c), impl.door.get()};
    } else if (auto* served = static_cast<Served*>(*socket_context)) {
      release(served);
      delete served;
      *socket_context = nullptr;
    }
  } catch (...) {
  }
}

void on_completed(void*, MHD_Connection* c, void** con_cls, MHD_RequestTerminationCode) {
  delete static_cast<Pending*>(*con_cls);
  *con_cls = nullptr;
  release(served_of(c));
}

// libmicrohttpd decodes the path and the query with this server's own rule (request_head.hpp):
// its decoder turned %00 into a NUL that ended the C string, so `/api/v1/health%00x` answered
// 200 and `result.json%00.png` served result.json (issue 38, 10).
size_t unescape(void*, MHD_Connection*, char* s) {
  return percent_decode_in_place(s);
}

bool holds_nul(std::string_view s) {
  return s.find("\xC0\x80") != std::string_view::npos || s.find('\0') != std::string_view::npos;
}

bool all_digits(const std::string& s) {
  return !s.empty() && s.size() <= 18 &&
         std::all_of(s.begin(), s.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
}

MHD_Result refuse(MHD_Connection* c, const Refusal& r) {
  return send_error(c, r.error, r.headers);
}

MHD_Result handle_request(void* cls, MHD_Connection* c, const char* url, const char* method,
                          const char* upload_data, size_t* upload_data_size, void** con_cls) {
  auto& impl = *static_cast<HttpServer::Impl*>(cls);
  auto* p = static_cast<Pending*>(*con_cls);
  if (!p) {
    // The head is here (it passed the front door, which runs the same screen).
    p = new Pending;
    *con_cls = p;
    HttpRequest& r = p->request;
    r.method = method;
    r.path = url;
    r.client = client_of(c);
    MHD_get_connection_values_n(c, MHD_GET_ARGUMENT_KIND, collect, &r.query);
    MHD_get_connection_values_n(c, MHD_HEADER_KIND, collect, &r.headers);
    for (auto& [k, v] : r.headers) k = lower(k);
    p->refused = impl.screen(r, &p->route);
    return MHD_YES;
  }
  if (*upload_data_size > 0) {
    // A body that trickles in holds one of the served slots: it has body_timeout_s in all
    // (with the idle timeout between bytes, at most their sum).
    if (Clock::now() - p->since > std::chrono::seconds(impl.limits.body_timeout_s)) return MHD_NO;
    if (!p->refused) {
      if (p->request.body.size() + *upload_data_size > impl.limits.max_body_bytes)
        p->refused =
            Refusal{HttpError(413, "the request body is larger than the server accepts"), {}};
      else
        p->request.body.append(upload_data, *upload_data_size);
    }
    *upload_data_size = 0;
    return MHD_YES;
  }
  if (p->refused) return refuse(c, *p->refused);
  HttpResponse res;
  try {
    if (!p->route) {
      if (!impl.not_found) throw HttpError(404, "no such resource: " + p->request.path);
      res.status = 404;
      impl.not_found(p->request, res);
    } else {
      p->route->handler(p->request, res);
    }
  } catch (const HttpError& e) {
    return send_error(c, e);
  } catch (const std::exception& e) {
    if (impl.map_error)
      if (const auto mapped = impl.map_error(e)) return send_error(c, *mapped);
    return send_error(c, HttpError(500, std::string("internal error: ") + e.what()));
  } catch (...) {
    return send_error(c, HttpError(500, "internal error"));
  }
  return impl.answer(c, std::move(res));
}

// No exception may cross into libmicrohttpd's C code: one that escapes the handling above (an
// allocation failing) closes this connection and nothing else.
MHD_Result on_request(void* cls, MHD_Connection* c, const char* url, const char* method,
                      const char*, const char* upload_data, size_t* upload_data_size,
                      void** con_cls) {
  try {
    return handle_request(cls, c, url, method, upload_data, upload_data_size, con_cls);
  } catch (...) {
    return MHD_NO;
  }
}

}  // namespace

// The answer to a whole head, if it is refused: the route it matches (set in *route), then the
// checks, then the application's head check; a path no route matches is not refused here (the
// not-found handler answers it).
std::optional<Refusal> HttpServer::Impl::screen(HttpRequest& r, const Route** route) const {
  *route = nullptr;
  try {
    if (r.path.size() > limits.max_path_bytes)
      throw HttpError(414, fmt::format("the path is longer than the {} bytes this server reads",
                                       limits.max_path_bytes));
    const std::string& m = r.method == "HEAD" ? std::string("GET") : r.method;
    std::set<std::string> methods;
    for (const auto& candidate : routes) {
      if (!valid_utf8(r.path)) break;
      auto captures = candidate.pattern.match(r.path);
      if (!captures) continue;
      if (candidate.method == m) {
        *route = &candidate;
        r.matches = std::move(*captures);
        break;
      }
      methods.insert(candidate.method);
      if (candidate.method == "GET") methods.insert("HEAD");
    }
    check(r, *route);
    if (!*route && !methods.empty()) {
      std::string allow;
      for (const auto& x : methods) allow += (allow.empty() ? "" : ", ") + x;
      return Refusal{HttpError(405, fmt::format("{} is not allowed here: {}", r.method, allow)),
                     {{"Allow", allow}}};
    }
    if (*route && head_check) head_check(r);
  } catch (const HttpError& e) {
    return Refusal{e, {}};
  }
  return std::nullopt;
}

void HttpServer::Impl::check(const HttpRequest& r, const Route* route) const {
  if (holds_nul(r.path)) throw HttpError(400, "the path holds a NUL (%00)");
  for (const auto& [k, v] : r.query)
    if (holds_nul(k) || holds_nul(v)) throw HttpError(400, "the query holds a NUL (%00)");
  if (!valid_utf8(r.path)) throw HttpError(400, "the path is not valid UTF-8");
  for (const auto& [k, v] : r.query)
    if (!valid_utf8(k) || !valid_utf8(v) || k.find('\0') != std::string::npos ||
        v.find('\0') != std::string::npos)
      throw HttpError(400, "the query is not valid UTF-8");
  int lengths = 0;
  std::string length;
  for (const auto& [k, v] : r.headers) {
    if (!valid_utf8(v) || v.find('\0') != std::string::npos || !valid_utf8(k))
      throw HttpError(400, "header " + k + ": not valid UTF-8 text");
    if (k == "content-length") ++lengths, length = v;
  }
  if (lengths > 1) throw HttpError(400, "more than one Content-Length header");
  const bool chunked = r.has_header("transfer-encoding");
  if (chunked && lengths) throw HttpError(400, "Content-Length together with Transfer-Encoding");
  if (chunked && lower(r.header("transfer-encoding")) != "chunked")
    throw HttpError(400, "Transfer-Encoding: only chunked is accepted");
  if (lengths && !all_digits(length))
    throw HttpError(400, "Content-Length: '" + length + "' is not a number of bytes");
  const std::uint64_t bytes = lengths ? std::stoull(length) : 0;
  if (bytes > limits.max_body_bytes)
    throw HttpError(413, "the request body is larger than the server accepts");
  if (route && (bytes > 0 || chunked)) {
    const std::string type = lower(r.header("content-type"));
    const std::string base = type.substr(0, type.find(';'));
    if (base != "application/json")
      throw HttpError(415, "the body must be JSON: send Content-Type: application/json");
  }
}

MHD_Result HttpServer::Impl::answer(MHD_Connection* c, HttpResponse res) {
  if (res.file_fd >= 0) {
    // libmicrohttpd reads the file as the socket drains (sendfile where it can) and closes it.
    MHD_Response* r = MHD_create_response_from_fd64(res.file_bytes, res.file_fd);
    if (!r) {
      ::close(res.file_fd);
      return send_error(c, HttpError(500, "cannot send the file"));
    }
    MHD_add_response_header(r, "Content-Type", res.content_type.c_str());
    for (const auto& [k, v] : res.headers) MHD_add_response_header(r, k.c_str(), v.c_str());
    return queue(c, res.status, r);
  }
  if (!res.stream) return send(c, res.status, res.body, res.content_type, res.headers);
  auto s = std::make_shared<Stream>();
  // The first chunk at once, before the pump can see the stream (later ones come from it).
  s->source = std::move(res.stream);
  try {
    StreamChunk first = s->source();
    s->pending = std::move(first.text);
    s->ended = !first.more;
  } catch (const std::exception& e) {
    s->pending = fmt::format("event: error\ndata: {}\n\n", error_body(e.what()));
    s->ended = true;
  }
  std::size_t open = 0;
  bool admitted = false;
  {
    std::lock_guard lock(m);
    std::erase_if(streams, [](const auto& x) {
      std::lock_guard l(x->m);
      return x->closed;
    });
    open = streams.size();
    if (open < limits.max_streams && !stopping) {
      s->connection = c;
      streams.push_back(s);
      admitted = true;
    }
  }
  // (Answered outside the lock: libmicrohttpd may hold its own while it calls on_connection,
  // which takes ours.)
  if (!admitted)
    return send_error(c, HttpError(503, fmt::format("{} event streams are open, the most this "
                                                    "server keeps: try again later",
                                                    open)));
  MHD_Response* resp = MHD_create_response_from_callback(
      MHD_SIZE_UNKNOWN, 16 * 1024, read_stream, new std::shared_ptr<Stream>(s), free_stream);
  if (!resp) return MHD_NO;
  MHD_add_response_header(resp, "Content-Type", res.content_type.c_str());
  for (const auto& [k, v] : res.headers) MHD_add_response_header(resp, k.c_str(), v.c_str());
  const MHD_Result ok = queue(c, res.status, resp);
  wake.notify_all();
  return ok;
}

// Every 500 ms: feed each stream.
void HttpServer::Impl::run_pump() {
  auto next_feed = Clock::now();
  std::mutex wait_m;
  while (!stopping) {
    {
      std::unique_lock l(wait_m);
      wake.wait_for(l, std::chrono::milliseconds(100));
    }
    const auto now = Clock::now();
    if (now < next_feed) continue;
    next_feed = now + std::chrono::milliseconds(500);
    std::vector<std::shared_ptr<Stream>> live;
    {
      std::lock_guard lock(m);
      live = streams;
    }
    for (auto& s : live) {
      {
        std::lock_guard l(s->m);
        if (s->closed || s->ended) continue;
      }
      StreamChunk chunk;
      try {
        chunk = s->source();
      } catch (const std::exception& e) {
        chunk = {fmt::format("event: error\ndata: {}\n\n", error_body(e.what())), false};
      }
      MHD_Connection* wake = nullptr;
      {
        std::lock_guard l(s->m);
        s->pending += chunk.text;
        if (!chunk.more) s->ended = true;
        if (s->suspended && (!s->pending.empty() || s->ended) && s->connection) {
          s->suspended = false;  // from here on only this thread may resume it
          wake = s->connection;
        }
      }
      // Outside the stream's lock: libmicrohttpd takes its own in here and may hold it while it
      // calls free_stream, which takes ours. A suspended connection cannot be closed, so it
      // is still there.
      if (wake) MHD_resume_connection(wake);
    }
  }
}

HttpServer::HttpServer(HttpLimits limits) : impl_(std::make_unique<Impl>()) {
  impl_->limits = limits;
}

HttpServer::~HttpServer() {
  stop();
}

void HttpServer::route(const std::string& method, const std::string& pattern, HttpHandler handler) {
  impl_->routes.push_back({method, RoutePattern(pattern), std::move(handler)});
}

void HttpServer::set_error_mapper(ErrorMapper mapper) {
  impl_->map_error = std::move(mapper);
}

void HttpServer::set_not_found(HttpHandler handler) {
  impl_->not_found = std::move(handler);
}

void HttpServer::set_head_check(HeadCheck check) {
  impl_->head_check = std::move(check);
}

namespace {

// libmicrohttpd needs a listening socket to run its loops as a pool; connections come only from
// the front door (MHD_add_connection), so it gets a Unix socket whose name is removed at once:
// no one can connect to it.
int unreachable_listen_socket() {
  char dir[] = "/tmp/settler-http-XXXXXX";
  if (!::mkdtemp(dir)) return -1;
  const std::string path = std::string(dir) + "/l";
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  std::strncpy(a.sun_path, path.c_str(), sizeof a.sun_path - 1);
  const bool ok =
      fd >= 0 && ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 && ::listen(fd, 1) == 0;
  ::unlink(path.c_str());
  ::rmdir(dir);
  if (!ok && fd >= 0) ::close(fd);
  return ok ? fd : -1;
}

}  // namespace

void HttpServer::start(const std::string& host, int port) {
  // poll(), not epoll: libmicrohttpd 0.9.75's edge-triggered epoll mode missed a client's
  // half-close after a response and kept such connections until the idle timeout (found by
  // fuzz_http); the front door's caps keep poll's sets small.
  const unsigned flags =
      MHD_USE_INTERNAL_POLLING_THREAD | MHD_USE_POLL | MHD_ALLOW_SUSPEND_RESUME | MHD_USE_ITC;
  const int listen_fd = unreachable_listen_socket();
  if (listen_fd < 0)
    throw std::runtime_error(fmt::format("cannot listen on {}:{} (no socket for the loops: {})",
                                         host, port, std::strerror(errno)));
  const Impl& l = *impl_;
  impl_->daemon = MHD_start_daemon(
      flags, 0, nullptr, nullptr, &on_request, impl_.get(), MHD_OPTION_LISTEN_SOCKET, listen_fd,
      MHD_OPTION_THREAD_POOL_SIZE, unsigned(std::max(1u, l.limits.loop_threads)),
      // Per loop thread, libmicrohttpd splits this limit, and past a thread's share it took a
      // lock it never gave back (0.9.75; fixed upstream in 1.0.0): one thread deadlocked with
      // its connections, found by review. The front door caps the total, so no thread's share
      // may be reachable: each is the whole.
      MHD_OPTION_CONNECTION_LIMIT,
      (l.limits.max_connections + 16) * std::max(1u, l.limits.loop_threads),
      MHD_OPTION_CONNECTION_TIMEOUT, l.limits.idle_timeout_s, MHD_OPTION_CONNECTION_MEMORY_LIMIT,
      std::size_t(128 * 1024), MHD_OPTION_NOTIFY_COMPLETED, &on_completed, impl_.get(),
      MHD_OPTION_NOTIFY_CONNECTION, &on_connection, impl_.get(), MHD_OPTION_STRICT_FOR_CLIENT, 1,
      MHD_OPTION_UNESCAPE_CALLBACK, &unescape, nullptr, MHD_OPTION_END);
  if (!impl_->daemon) {
    ::close(listen_fd);
    throw std::runtime_error(
        fmt::format("cannot listen on {}:{} (the HTTP loops did not start)", host, port));
  }
  DoorLimits d;
  d.head = {l.limits.max_head_bytes, l.limits.max_headers, l.limits.max_query_params,
            l.limits.max_path_bytes};
  d.max_waiting = l.limits.max_waiting;
  d.max_waiting_per_client = l.limits.max_waiting_per_client;
  d.max_served = l.limits.max_connections;
  d.max_served_per_client = l.limits.max_connections_per_client;
  d.header_timeout_ms = l.limits.header_timeout_ms;
  Impl* impl = impl_.get();
  impl_->door = std::make_unique<FrontDoor>(
      d,
      [impl](HttpRequest& r) {
        const Route* route = nullptr;
        return impl->screen(r, &route);
      },
      [impl](int fd, const sockaddr* a, socklen_t n) {
        return MHD_add_connection(impl->daemon, fd, a, n) == MHD_YES;
      });
  try {
    impl_->door->start(host, port);
  } catch (...) {
    MHD_stop_daemon(impl_->daemon);
    impl_->daemon = nullptr;
    impl_->door.reset();
    throw;
  }
  impl_->stopping = false;
  impl_->pump = std::thread([this] { impl_->run_pump(); });
}

void HttpServer::stop() {
  if (!impl_ || !impl_->daemon) return;
  impl_->stopping = true;
  impl_->wake.notify_all();
  if (impl_->pump.joinable()) impl_->pump.join();
  impl_->door->stop();  // no new connection from here on
  // No connection may stay suspended when the daemon stops: end every stream, wake it, and give
  // the loops a moment to send the last chunk.
  std::vector<MHD_Connection*> wake;
  {
    std::lock_guard lock(impl_->m);
    for (auto& s : impl_->streams) {
      std::lock_guard l(s->m);
      s->ended = true;
      if (s->suspended && s->connection) {
        s->suspended = false;
        wake.push_back(s->connection);
      }
    }
  }
  for (auto* c : wake) MHD_resume_connection(c);
  for (int i = 0; i < 100; ++i) {
    bool open = false;
    {
      std::lock_guard lock(impl_->m);
      for (auto& s : impl_->streams) {
        std::lock_guard l(s->m);
        open = open || (!s->closed && s->suspended);
      }
    }
    if (!open) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  MHD_stop_daemon(impl_->daemon);
  impl_->daemon = nullptr;
  impl_->door.reset();
  std::lock_guard lock(impl_->m);
  impl_->streams.clear();
}

int HttpServer::port() const {
  return impl_->door ? impl_->door->port() : 0;
}

HttpServer::Counts HttpServer::counts() const {
  Counts c;
  if (impl_->door) {
    const FrontDoor::Counts d = impl_->door->counts();
    c.waiting = d.waiting;
    c.connections = d.waiting + d.served;
    c.closed_for_slow_heads = d.closed_for_slow_heads;
    c.closed_for_room = d.closed_for_room;
    c.refused_heads = d.refused_heads;
  }
  std::lock_guard lock(impl_->m);
  for (const auto& s : impl_->streams) {
    std::lock_guard l(s->m);
    c.streams += s->closed ? 0 : 1;
  }
  return c;
}

}  // namespace settler::web
