// The strict request-head reader on its own (web/request_head.hpp): what it takes, what it waits
// for, and each refusal with its status. The server-level tests (test_web_hardening) hold the
// same cases end to end.
#include <gtest/gtest.h>

#include "request_head.hpp"

using namespace settler::web;

namespace {

HeadRead read(const std::string& bytes, HeadLimits limits = {}) {
  return read_request_head(bytes, limits);
}

int refused(const std::string& bytes, HeadLimits limits = {}) {
  const HeadRead r = read(bytes, limits);
  return r.status == HeadRead::kRefused ? r.error->status : 0;
}

}  // namespace

TEST(RequestHead, AWholeHeadIsReadWithItsQueryDecodedAndItsLength) {
  const std::string head =
      "GET /api/v1/jobs?campaign=a%20b&state=done+x&flag HTTP/1.1\r\nHost: x\r\n"
      "X-Thing:   spaced value\r\n\r\n";
  const HeadRead r = read("\r\n" + head + "BODY");
  ASSERT_EQ(r.status, HeadRead::kComplete);
  EXPECT_EQ(r.head_bytes, head.size() + 2);
  EXPECT_EQ(r.request.method, "GET");
  EXPECT_EQ(r.request.path, "/api/v1/jobs");
  ASSERT_EQ(r.request.query.size(), 3u);
  EXPECT_EQ(r.request.query[0], (std::pair<std::string, std::string>{"campaign", "a b"}));
  EXPECT_EQ(r.request.query[1].second, "done x");
  EXPECT_EQ(r.request.query[2].first, "flag");
  EXPECT_EQ(r.request.header("x-thing"), "spaced value");
}

TEST(RequestHead, AHeadWithoutItsBlankLineWaits) {
  EXPECT_EQ(read("GET / HTTP/1.1\r\nHost: x\r\n").status, HeadRead::kIncomplete);
  EXPECT_EQ(read("GET / HTTP/1.1\r").status, HeadRead::kIncomplete);
  EXPECT_EQ(read("").status, HeadRead::kIncomplete);
}

TEST(RequestHead, PercentDecodingKeepsANulVisible) {
  const HeadRead r = read("GET /a%00b%zz HTTP/1.1\r\nHost: x\r\n\r\n");
  ASSERT_EQ(r.status, HeadRead::kComplete);
  EXPECT_EQ(r.request.path,
            "/a\xC0\x80"
            "b%zz");
  EXPECT_EQ(percent_decode("%41%42%4"), "AB%4");
}

TEST(RequestHead, EachMalformedHeadIsRefusedWithItsStatus) {
  const std::string h = "Host: x\r\n";
  struct Case {
    std::string bytes;
    int status;
  };
  const std::vector<Case> cases = {
      {"GET / HTTP/1.1\nHost: x\n\n", 400},                    // bare LF
      {"GET / HTTP/1.1\r\nHost: x\rx\r\n\r\n", 400},           // bare CR
      {"GET / HTTP/1.1\r\n" + h + "X: 1\r\n 2\r\n\r\n", 400},  // obs-fold
      {"GET / HTTP/1.1\r\nHost : x\r\n\r\n", 400},             // space before ':'
      {"GET / HTTP/1.1\r\n" + h + "NoColon\r\n\r\n", 400},     // no ':'
      {"GET / HTTP/1.1\r\n" + h +
           "X: a\x01"
           "b\r\n\r\n",
       400},                                             // control byte
      {"GET / HTTP/1.1\r\n\r\n", 400},                   // no Host
      {"GET / HTTP/1.1\r\n" + h + h + "\r\n", 400},      // two Hosts
      {"GET  / HTTP/1.1\r\n" + h + "\r\n", 400},         // two spaces
      {"GET http://x/ HTTP/1.1\r\n" + h + "\r\n", 400},  // absolute form
      {"GET /a#b HTTP/1.1\r\n" + h + "\r\n", 400},       // fragment
      {"G(T / HTTP/1.1\r\n" + h + "\r\n", 400},          // method not a token
      {"GET / HTTP/2.0\r\n" + h + "\r\n", 505},
      {"GET / HTTX/1.1\r\n" + h + "\r\n", 400},
      {"POST / HTTP/1.1\r\n" + h + "Content-Length: +5\r\n\r\n", 400},
      {"POST / HTTP/1.1\r\n" + h + "Content-Length: 0x2\r\n\r\n", 400},
      {"POST / HTTP/1.1\r\n" + h + "Content-Length: -1\r\n\r\n", 400},
      {"POST / HTTP/1.1\r\n" + h + "Content-Length: 2, 2\r\n\r\n", 400},
      {"POST / HTTP/1.1\r\n" + h + "Content-Length: 2\r\nContent-Length: 2\r\n\r\n", 400},
      {"POST / HTTP/1.1\r\n" + h + "Content-Length:\r\n\r\n", 400},
      {"POST / HTTP/1.1\r\n" + h + "Content-Length: 2\r\nTransfer-Encoding: chunked\r\n\r\n", 400},
      {"POST / HTTP/1.1\r\n" + h + "Transfer-Encoding: xchunked\r\n\r\n", 501},
      {"POST / HTTP/1.1\r\n" + h + "Transfer-Encoding: gzip, chunked\r\n\r\n", 400},
      {"POST / HTTP/1.0\r\nTransfer-Encoding: chunked\r\n\r\n", 400},
      {"POST / HTTP/1.1\r\n" + h + "Expect: 200-ok\r\n\r\n", 417},
      {"POST / HTTP/1.1\r\n" + h + "Content-Length: 2 \r\n\r\n", 400},        // trailing space
      {"GET / HTTP/1.1\r\n" + h + "Authorization: Bearer t\t\r\n\r\n", 400},  // and tab
      {"\r\n\r\n\r\n\r\n\r\nGET / HTTP/1.1\r\n" + h + "\r\n", 400},           // five empty lines
  };
  for (const auto& c : cases) EXPECT_EQ(refused(c.bytes), c.status) << c.bytes;
  // A bad line ending is refused as soon as it is seen, before the head is whole.
  EXPECT_EQ(refused("GET / HTTP/1.1\nHo"), 400);
}

TEST(RequestHead, TheLimitsAreHeld) {
  HeadLimits l;
  l.max_head_bytes = 200;
  l.max_headers = 3;
  l.max_query_params = 4;
  l.max_path_bytes = 50;
  EXPECT_EQ(refused("GET / HTTP/1.1\r\nHost: x\r\nX: " + std::string(300, 'a'), l), 431);
  EXPECT_EQ(refused("GET / HTTP/1.1\r\nHost: x\r\nA: 1\r\nB: 2\r\nC: 3\r\n\r\n", l), 431);
  EXPECT_EQ(refused("GET /?a&b&c&d&e HTTP/1.1\r\nHost: x\r\n\r\n", l), 400);
  EXPECT_EQ(read("GET /?a&b&c&d HTTP/1.1\r\nHost: x\r\n\r\n", l).status, HeadRead::kComplete);
  EXPECT_EQ(refused("GET /" + std::string(60, 'a') + " HTTP/1.1\r\nHost: x\r\n\r\n", l), 414);
  // A request line past the limit is refused before its end arrives.
  EXPECT_EQ(refused("GET /" + std::string(150, 'a'), l), 414);
  // HTTP/1.0 needs no Host.
  EXPECT_EQ(read("GET / HTTP/1.0\r\n\r\n", l).status, HeadRead::kComplete);
}

// Found by fuzz_request_head (CI, 2026-12-24): a request line exactly at the early limit
// (max_path_bytes + 64 bytes) whose CR had arrived without its LF was refused, and the same
// bytes with the LF were waited for: a slow client was refused for its timing. The CR that may
// begin the line's CRLF is not counted into the line.
TEST(RequestHead, TheEarlyLengthLimitDoesNotCountTheCrOfALineEnd) {
  HeadLimits l;
  l.max_path_bytes = 50;
  const std::string line = "GET /" + std::string(50 + 64 - 5, 'a');  // 114 bytes: at the limit
  ASSERT_EQ(line.size(), 114u);
  EXPECT_EQ(read(line, l).status, HeadRead::kIncomplete);
  EXPECT_EQ(read(line + "\r", l).status, HeadRead::kIncomplete);
  EXPECT_EQ(read(line + "\r\n", l).status, HeadRead::kIncomplete);
  EXPECT_EQ(refused(line + "a", l), 414);         // one byte past it, the line is too long
  EXPECT_EQ(refused(line + "\r\n\r\n", l), 400);  // whole: not 'METHOD /path HTTP/1.1'
}
