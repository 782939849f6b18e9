// A small HTTP/1.1 server for the service's API and pages, over GNU libmicrohttpd (chosen over
// cpp-httplib, whose thread-per-connection model let 16 slow or streaming clients hold every
// worker). A front door (front_door.hpp) accepts every connection and waits for its request
// head on one poll loop, so an idle or slow client holds a socket and a few bytes, never a
// thread; it reads the head strictly (request_head.hpp), answers refusals itself from the head
// alone, and hands whole heads to libmicrohttpd's loop threads, which run the handlers. One
// request per connection (every answer says Connection: close), so every request passes the
// front door. Event streams are parked (suspended) between writes and fed by one pump thread.
// Any exception in a handler becomes a JSON error: nothing a client sends ends the process.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace settler::web {

struct HttpLimits {
  std::size_t max_body_bytes = 1 << 20;
  std::size_t max_path_bytes = 4096;         // longer paths get 414
  std::size_t max_head_bytes = 32768;        // longer request heads get 431
  std::size_t max_headers = 100;             // more header lines: 431
  std::size_t max_query_params = 256;        // more: 400
  unsigned max_waiting = 4096;               // connections waiting for their request head, in all
                                             // (at most the descriptor limit less 512)
  unsigned max_waiting_per_client = 256;     // ... per remote address; past either cap the
                                             // oldest waiting one is closed to make room
  unsigned max_connections = 256;            // requests being served at once; past it 503
  unsigned max_connections_per_client = 32;  // ... per remote address, the same way
  unsigned max_streams = 64;                 // event streams open at once; 503 past it
  unsigned loop_threads = 4;                 // event loops; handlers run on them
  unsigned idle_timeout_s = 20;              // no byte either way for this long: closed
  unsigned body_timeout_s = 30;        // a request body whole within this of its head, else closed
  unsigned header_timeout_ms = 10000;  // a request head within this of the connection
};

using Fields = std::vector<std::pair<std::string, std::string>>;

struct HttpRequest {
  std::string method, path;          // path percent-decoded, without the query
  Fields query, headers;             // decoded; header names lower-case
  std::string body, client;          // client: the remote address
  std::vector<std::string> matches;  // the pattern's placeholders, [0] the whole path

  bool has_header(std::string_view name) const;
  std::string header(std::string_view name) const;  // "" if absent
  bool has_param(std::string_view name) const;
  std::string param(std::string_view name) const;  // "" if absent
};

// What a stream's source gives the pump on each call: text to send (may be empty) and whether
// the stream goes on after it.
struct StreamChunk {
  std::string text;
  bool more = true;
};
using StreamSource = std::function<StreamChunk()>;

struct HttpResponse {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  Fields headers;
  StreamSource stream;  // set: a chunked stream fed by the pump, `body` unused
  // >= 0: send this open file's `file_bytes` from its start, read by the server as the client
  // takes it (memory bounded whatever the size); the server closes it. `body` unused.
  int file_fd = -1;
  std::uint64_t file_bytes = 0;
};

// Thrown by a handler (or by the request checks) to answer with a status; the body is
// {"error": message, "field": field} (the field only when one is named).
struct HttpError : std::runtime_error {
  HttpError(int status, std::string message, std::string field = "")
      : std::runtime_error(std::move(message)), status(status), field(std::move(field)) {}
  int status;
  std::string field;
};

using HttpHandler = std::function<void(const HttpRequest&, HttpResponse&)>;

// {"error": message, "field": field}: never throws, whatever bytes the message holds.
std::string error_body(const std::string& message, const std::string& field = "");

class HttpServer {
 public:
  explicit HttpServer(HttpLimits limits);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  // A handler for METHOD (GET also answers HEAD) on paths matching `pattern` whole (see
  // route_pattern.hpp: `{name}` one segment, `{name...}` the rest). Routes are tried in the order
  // added. A path that matches a route of another method gets 405 with Allow; one that matches none
  // gets the not-found handler or a JSON 404.
  void route(const std::string& method, const std::string& pattern, HttpHandler handler);
  void set_not_found(HttpHandler handler);
  // Turns an exception a handler let through into an answer (a full disk into 507, say);
  // nothing: the generic 500.
  using ErrorMapper = std::function<std::optional<HttpError>(const std::exception&)>;
  void set_error_mapper(ErrorMapper mapper);
  // Run on every routed request once its head is read, before its body is (a handler's own
  // checks run after the body): throw HttpError to answer at once (a 401 for a write without
  // the token never waits for a 1 MiB body).
  using HeadCheck = std::function<void(const HttpRequest&)>;
  void set_head_check(HeadCheck check);

  // Listens on host:port (port 0: any free one) and serves from background threads; throws
  // std::runtime_error naming host:port if it cannot.
  void start(const std::string& host, int port);
  void stop();
  int port() const;

  struct Counts {
    unsigned connections = 0, streams = 0;    // connections: waiting for a head or served
    unsigned waiting = 0;                     // ... of them waiting for their head
    std::uint64_t closed_for_slow_heads = 0;  // since start: heads past the deadline
    std::uint64_t closed_for_room = 0;        // idle connections closed for a newer one
    std::uint64_t refused_heads = 0;          // heads answered with an error before any body
  };
  Counts counts() const;

  struct Impl;  // public for the C callbacks in http.cpp

 private:
  std::unique_ptr<Impl> impl_;
};

// True when `s` is well-formed UTF-8 (no overlong forms, surrogates or code points past U+10FFFF).
bool valid_utf8(std::string_view s);

// a == b in time that depends only on their lengths (for secrets).
bool equal_in_constant_time(std::string_view a, std::string_view b);

}  // namespace settler::web
