// libFuzzer harness: a sweep document as `settler submit` and POST /api/v1/campaigns read it,
// down to the scene builder and validity limits of every point (at most 8 points, to keep each
// execution short). Refusals are exceptions; nothing may crash.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "io/strict_json.hpp"
#include "sweep.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace settler;
  try {
    const auto doc =
        io::parse_strict_json(std::string_view(reinterpret_cast<const char*>(data), size));
    orchestrator::SweepLimits limits;
    limits.max_jobs = 8;
    const auto sweep = orchestrator::sweep_from_json(doc, limits);
    for (const auto& j : sweep.jobs()) (void)orchestrator::job_from_params(j.params());
  } catch (const std::exception&) {
  }
  return 0;
}
