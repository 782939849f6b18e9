// The strict request-head reader (see request_head.hpp). What it refuses, each by name:
//   400  a bare LF or bare CR; an obs-folded line; a header name that is not a token (`Host :`);
//        a control byte in a value, or whitespace after it; more than four empty lines first; a
//        request line that is not `METHOD SP /target SP HTTP/1.x`; a missing or second Host
//        (HTTP/1.1); a second Content-Length, or one that is not plain digits (`+5`, `0x2`, `-1`,
//        `2, 2`); Content-Length with Transfer-Encoding; a Transfer-Encoding in which chunked is
//        not the only coding; too many query pieces
//   414  a target longer than max_path_bytes
//   417  an Expect other than 100-continue
//   431  a head past max_head_bytes, or past max_headers lines
//   501  a transfer coding this server does not implement (`xchunked`)
//   505  an HTTP version other than 1.0 and 1.1
#include "request_head.hpp"

#include <algorithm>
#include <cctype>
#include <vector>

#include <fmt/format.h>

namespace settler::web {

namespace {

bool is_tchar(char c) {
  const auto u = static_cast<unsigned char>(c);
  if (std::isalnum(u)) return true;
  return std::string_view("!#$%&'*+-.^_`|~").find(c) != std::string_view::npos;
}

bool is_token(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), is_tchar);
}

std::string lower(std::string_view s) {
  std::string out(s);
  for (auto& c : out) c = char(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

HeadRead refuse(int status, std::string message) {
  HeadRead r;
  r.status = HeadRead::kRefused;
  r.error = HttpError(status, std::move(message));
  return r;
}

// The line endings of the bytes so far: a LF must follow a CR and a CR be followed by a LF.
// Returns the head's length (to its blank line) when whole, 0 when not yet, and sets `bad`.
std::size_t head_end(std::string_view b, std::string& bad) {
  for (std::size_t i = 0; i < b.size(); ++i) {
    if (b[i] == '\n' && (i == 0 || b[i - 1] != '\r')) {
      bad = "a line ends in a bare LF: lines of a request head end in CRLF";
      return 0;
    }
    if (b[i] == '\r' && i + 1 < b.size() && b[i + 1] != '\n') {
      bad = "a bare CR in the request head";
      return 0;
    }
    if (b[i] == '\n' && i >= 3 && b.substr(i - 3, 4) == "\r\n\r\n") return i + 1;
  }
  return 0;
}

std::optional<HttpError> read_request_line(std::string_view line, HttpRequest& r,
                                           std::string& raw_target, bool& http10,
                                           const HeadLimits& limits) {
  const std::size_t a = line.find(' ');
  const std::size_t b = a == std::string_view::npos ? a : line.find(' ', a + 1);
  if (b == std::string_view::npos || line.find(' ', b + 1) != std::string_view::npos)
    return HttpError(400, "the request line is not 'METHOD /path HTTP/1.1'");
  const std::string_view method = line.substr(0, a), target = line.substr(a + 1, b - a - 1),
                         version = line.substr(b + 1);
  if (!is_token(method)) return HttpError(400, "the method is not a token");
  if (version.size() != 8 || version.substr(0, 5) != "HTTP/" || !std::isdigit(version[5]) ||
      version[6] != '.' || !std::isdigit(version[7]))
    return HttpError(400, "the request line does not end in an HTTP version");
  if (version != "HTTP/1.1" && version != "HTTP/1.0")
    return HttpError(505, fmt::format("{} is not served: HTTP/1.1 or 1.0", version));
  http10 = version == "HTTP/1.0";
  if (target.size() > limits.max_path_bytes)
    return HttpError(414, fmt::format("the path is longer than the {} bytes this server reads",
                                      limits.max_path_bytes));
  if (target.empty() || target.front() != '/')
    return HttpError(400, "the request target must be a path starting with '/'");
  for (const char c : target)
    if (static_cast<unsigned char>(c) <= 0x20 || c == 0x7F || c == '#')
      return HttpError(400, "the request target holds a control byte, a space or '#'");
  r.method = std::string(method);
  raw_target = std::string(target);
  return std::nullopt;
}

std::optional<HttpError> read_query(std::string_view q, HttpRequest& r, const HeadLimits& limits) {
  if (q.empty()) return std::nullopt;
  const std::size_t pieces = std::size_t(std::count(q.begin(), q.end(), '&')) + 1;
  if (pieces > limits.max_query_params)
    return HttpError(400, fmt::format("the query has {} parameters, more than the {} this server "
                                      "reads",
                                      pieces, limits.max_query_params));
  while (!q.empty()) {
    const std::size_t amp = q.find('&');
    std::string_view piece = q.substr(0, amp);
    q = amp == std::string_view::npos ? std::string_view() : q.substr(amp + 1);
    if (piece.empty()) continue;
    std::string p(piece);
    std::replace(p.begin(), p.end(), '+', ' ');
    const std::size_t eq = p.find('=');
    r.query.emplace_back(percent_decode(p.substr(0, eq)),
                         eq == std::string::npos ? "" : percent_decode(p.substr(eq + 1)));
  }
  return std::nullopt;
}

std::optional<HttpError> read_header_line(std::string_view line, HttpRequest& r) {
  if (line.front() == ' ' || line.front() == '\t')
    return HttpError(400, "a header line is folded (obs-fold): send each header on one line");
  const std::size_t colon = line.find(':');
  if (colon == std::string_view::npos) return HttpError(400, "a header line has no ':'");
  const std::string_view name = line.substr(0, colon);
  if (!is_token(name))
    return HttpError(400, fmt::format("header name '{}' is not a token (no spaces before ':')",
                                      std::string(name.substr(0, 64))));
  std::string_view value = line.substr(colon + 1);
  while (!value.empty() && (value.front() == ' ' || value.front() == '\t')) value.remove_prefix(1);
  // Trailing whitespace is refused, not trimmed: libmicrohttpd, which reads the head again,
  // keeps it, and a value the two read differently (`Content-Length: 2 `) brought back its
  // doubled 400 (found by review).
  if (!value.empty() && (value.back() == ' ' || value.back() == '\t'))
    return HttpError(400, fmt::format("header {}: whitespace after its value", name));
  for (const char c : value) {
    const auto u = static_cast<unsigned char>(c);
    if ((u < 0x20 && c != '\t') || u == 0x7F)
      return HttpError(400, fmt::format("header {}: a control byte in its value", name));
  }
  r.headers.emplace_back(lower(name), std::string(value));
  return std::nullopt;
}

// What the headers say together: one Host, one plain Content-Length, a framing that is not
// ambiguous, an expectation this server meets.
std::optional<HttpError> check_framing(const HttpRequest& r, bool http10) {
  int hosts = 0, lengths = 0, encodings = 0;
  std::string length, encoding, expect;
  for (const auto& [k, v] : r.headers) {
    if (k == "host") ++hosts;
    if (k == "content-length") ++lengths, length = v;
    if (k == "transfer-encoding") ++encodings, encoding = lower(v);
    if (k == "expect") expect = lower(v);
  }
  if (hosts > 1) return HttpError(400, "more than one Host header");
  if (hosts == 0 && !http10) return HttpError(400, "an HTTP/1.1 request needs a Host header");
  if (lengths > 1) return HttpError(400, "more than one Content-Length header");
  if (lengths &&
      (length.empty() || length.size() > 18 ||
       !std::all_of(length.begin(), length.end(), [](char c) { return c >= '0' && c <= '9'; })))
    return HttpError(400, "Content-Length: '" + length.substr(0, 64) +
                              "' is not a number of bytes (digits only)");
  if (encodings && lengths) return HttpError(400, "Content-Length together with Transfer-Encoding");
  if (encodings > 1) return HttpError(400, "more than one Transfer-Encoding header");
  if (encodings && http10) return HttpError(400, "Transfer-Encoding in an HTTP/1.0 request");
  if (encodings && encoding != "chunked") {
    std::vector<std::string> codings;
    for (std::string_view rest = encoding; !rest.empty();) {
      const std::size_t comma = rest.find(',');
      codings.emplace_back(trim(rest.substr(0, comma)));
      rest = comma == std::string_view::npos ? std::string_view() : rest.substr(comma + 1);
    }
    if (std::find(codings.begin(), codings.end(), "chunked") != codings.end())
      return HttpError(400, "Transfer-Encoding: chunked must be the only coding");
    return HttpError(501, "Transfer-Encoding: '" + encoding.substr(0, 64) +
                              "' is not implemented: only chunked");
  }
  if (!expect.empty() && expect != "100-continue")
    return HttpError(417, "Expect: only 100-continue is met");
  return std::nullopt;
}

}  // namespace

HeadRead read_request_head(std::string_view bytes, const HeadLimits& limits) {
  // Empty lines before the request line are ignored (RFC 9112 2.2).
  std::size_t start = 0;
  while (bytes.substr(start, 2) == "\r\n") start += 2;
  if (start > 8) return refuse(400, "more than four empty lines before the request line");
  const std::string_view b = bytes.substr(start);
  std::string bad;
  const std::size_t end = head_end(b.substr(0, limits.max_head_bytes), bad);
  if (!bad.empty()) return refuse(400, bad);
  // A request line already too long for its target is refused as that, whole or not. A CR at
  // the end of the bytes so far may begin the line's CRLF: it is not counted into the line, or
  // the same line would be refused while its LF is on the way and waited for once it came.
  const std::size_t line_end = b.find("\r\n");
  const std::size_t line_so_far =
      line_end != std::string_view::npos ? line_end : b.size() - (b.ends_with('\r') ? 1 : 0);
  if (line_so_far > limits.max_path_bytes + 64)
    return refuse(414, fmt::format("the path is longer than the {} bytes this server reads",
                                   limits.max_path_bytes));
  if (end == 0) {
    if (b.size() >= limits.max_head_bytes)
      return refuse(431, fmt::format("the request head is longer than the {} bytes this server "
                                     "reads",
                                     limits.max_head_bytes));
    return {};
  }
  HeadRead out;
  HttpRequest& r = out.request;
  std::string_view rest = b.substr(0, end - 4);  // without the blank line
  const std::size_t eol = rest.find("\r\n");
  std::string raw_target;
  bool http10 = false;
  if (auto e = read_request_line(rest.substr(0, eol), r, raw_target, http10, limits))
    return refuse(e->status, e->what());
  rest = eol == std::string_view::npos ? std::string_view() : rest.substr(eol + 2);
  std::size_t lines = 0;
  while (!rest.empty()) {
    const std::size_t n = rest.find("\r\n");
    const std::string_view line = rest.substr(0, n);
    rest = n == std::string_view::npos ? std::string_view() : rest.substr(n + 2);
    if (++lines > limits.max_headers)
      return refuse(431, fmt::format("more than {} header lines", limits.max_headers));
    if (auto e = read_header_line(line, r)) return refuse(e->status, e->what());
  }
  if (auto e = check_framing(r, http10)) return refuse(e->status, e->what());
  const std::size_t q = raw_target.find('?');
  r.path = percent_decode(std::string_view(raw_target).substr(0, q));
  if (q != std::string::npos)
    if (auto e = read_query(std::string_view(raw_target).substr(q + 1), r, limits))
      return refuse(e->status, e->what());
  out.status = HeadRead::kComplete;
  out.head_bytes = start + end;
  return out;
}

std::size_t percent_decode_in_place(char* s) {
  const auto hex = [](char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  char* out = s;
  for (const char* in = s; *in;) {
    const int hi = in[0] == '%' ? hex(in[1]) : -1, lo = hi >= 0 ? hex(in[2]) : -1;
    if (lo < 0) {
      *out++ = *in++;
      continue;
    }
    const char c = char(hi * 16 + lo);
    if (c == '\0')
      *out++ = char(0xC0), *out++ = char(0x80);
    else
      *out++ = c;
    in += 3;
  }
  *out = '\0';
  return std::size_t(out - s);
}

std::string percent_decode(std::string_view s) {
  // (A raw NUL cannot be in a target the reader accepted; a copy is made safe anyway.)
  std::string buf(s);
  buf.erase(std::remove(buf.begin(), buf.end(), '\0'), buf.end());
  buf.resize(percent_decode_in_place(buf.data()));
  return buf;
}

}  // namespace settler::web
