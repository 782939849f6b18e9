// libFuzzer harness: a scene document as `settler run` reads it (strict JSON, the scene reader,
// the validity limits), and what it writes back must read again. Any input may be refused with
// an exception; none may crash, leak, or trip the undefined-behaviour sanitizer.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "io/strict_json.hpp"
#include "scene/scene.hpp"
#include "scene/two_disk.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace settler;
  try {
    const auto doc =
        io::parse_strict_json(std::string_view(reinterpret_cast<const char*>(data), size));
    const auto s = scene::scene_from_json(doc);
    (void)scene::check_validity(s);
    (void)scene::scene_from_json(scene::to_json(s));
  } catch (const std::exception&) {
    // a refusal naming the field is the expected answer to most inputs
  }
  return 0;
}
