// Strict user input for the verbs (see input.hpp).
#include "input.hpp"

#include <fstream>

#include <fmt/format.h>

#include "io/strict_json.hpp"

namespace settler::cli {

nlohmann::json read_json_document(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read");
  // Read at most one byte past the limit: `settler submit /dev/zero` read until the machine ran
  // out of memory (issue 38).
  std::string text(kMaxDocumentBytes + 1, '\0');
  in.read(text.data(), std::streamsize(text.size()));
  text.resize(std::size_t(in.gcount()));
  if (text.size() > kMaxDocumentBytes)
    throw std::invalid_argument(
        fmt::format("{}: larger than {} MiB, more than any scene or sweep "
                    "document needs",
                    path, kMaxDocumentBytes >> 20));
  try {
    return io::parse_strict_json(text);
  } catch (const io::JsonDocumentError& e) {
    throw std::invalid_argument(path + ": " + e.what());
  }
}

CLI::Validator whole_number_in(std::int64_t lo, std::int64_t hi) {
  return CLI::Validator(
      [lo, hi](std::string& s) -> std::string {
        const bool digits =
            !s.empty() && s.size() <= 18 && s.find_first_not_of("0123456789") == std::string::npos;
        if (!digits || std::stoll(s) < lo || std::stoll(s) > hi)
          return fmt::format("'{}' is not a whole number in [{}, {}]", s, lo, hi);
        return "";
      },
      fmt::format("INT in [{}, {}]", lo, hi));
}

}  // namespace settler::cli
