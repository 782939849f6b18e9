// libFuzzer harness: the strict request-head reader (web/request_head.hpp) on any bytes. Beyond
// not crashing, it holds the reader's contract: a whole head ends in its blank line and reads the
// same from its own bytes; a refusal is a 4xx or 5xx; and the verdict is monotone: no prefix of
// a head that is still incomplete is refused (else a slow client would be refused for its
// timing), and a refused one stays refused as more bytes come.
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "request_head.hpp"

using settler::web::HeadLimits;
using settler::web::HeadRead;
using settler::web::read_request_head;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  HeadLimits limits;
  limits.max_head_bytes = 4096;
  limits.max_path_bytes = 512;
  limits.max_headers = 20;
  limits.max_query_params = 16;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  const HeadRead r = read_request_head(bytes, limits);
  const HeadRead half = read_request_head(bytes.substr(0, size / 2), limits);
  switch (r.status) {
    case HeadRead::kComplete: {
      if (r.head_bytes > size || bytes.substr(r.head_bytes - 4, 4) != "\r\n\r\n") std::abort();
      const HeadRead again = read_request_head(bytes.substr(0, r.head_bytes), limits);
      if (again.status != HeadRead::kComplete || again.request.path != r.request.path ||
          again.request.headers != r.request.headers)
        std::abort();
      break;
    }
    case HeadRead::kRefused:
      if (!r.error || r.error->status < 400 || r.error->status > 599) std::abort();
      break;
    case HeadRead::kIncomplete:
      if (half.status != HeadRead::kIncomplete) std::abort();
      break;
  }
  if (half.status == HeadRead::kRefused && r.status != HeadRead::kRefused) std::abort();
  return 0;
}
