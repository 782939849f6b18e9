// The strict reader of an HTTP/1.1 request head (RFC 9112), run on the raw bytes before any
// HTTP library sees them (web/front_door.hpp). libmicrohttpd 0.9.75 accepted an obs-folded
// Content-Length (request smuggling), bare LF, a bare CR inside a value, two Host headers, and
// answered its own 400s with the status line twice (issue 38, 3 and 12); here each is refused
// once, with a message that names it, and anything ambiguous is refused rather than guessed.
// A pure function of the bytes: unit-tested and fuzzed on its own.
#pragma once

#include "http.hpp"

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace settler::web {

struct HeadLimits {
  std::size_t max_head_bytes = 32 * 1024;  // past it without an end: 431
  std::size_t max_headers = 100;           // more header lines: 431
  std::size_t max_query_params = 256;      // more '&'-separated pieces: 400
  std::size_t max_path_bytes = 4096;       // longer (raw) targets: 414
};

struct HeadRead {
  enum Status { kIncomplete, kComplete, kRefused } status = kIncomplete;
  HttpRequest request;             // when complete: method, path and query decoded, headers
  std::size_t head_bytes = 0;      // when complete: the head's length, its blank line included
  std::optional<HttpError> error;  // when refused
};

// Reads the head at the start of `bytes` (the bytes received so far). Incomplete: more may make
// it whole; refused: no more bytes can make it acceptable.
HeadRead read_request_head(std::string_view bytes, const HeadLimits& limits);

// Percent-decoding as this server does it everywhere (the path, each query key and value): %00
// becomes C0 80, the overlong form of NUL, which no valid UTF-8 holds, so the checks refuse it
// by name instead of a C string ending early; invalid escapes stay as they are. In place on a C
// string (libmicrohttpd's unescape callback), returning the new length, or on a copy.
std::size_t percent_decode_in_place(char* s);
std::string percent_decode(std::string_view s);

}  // namespace settler::web
