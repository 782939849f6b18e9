// Strict JSON reading (see strict_json.hpp): the parser's callback keeps a stack of the objects
// and arrays it is inside, with the keys each object has seen.
#include "strict_json.hpp"

#include <set>
#include <vector>

namespace settler::io {

using nlohmann::json;

namespace {

struct Frame {
  bool array = false;
  std::size_t index = 0;  // the element being read, in an array
  std::set<std::string> keys;
  std::string key;  // the member being read, in an object
};

std::string path_of(const std::vector<Frame>& stack, const std::string& last = "") {
  std::string p;
  for (std::size_t i = 0; i < stack.size(); ++i) {
    const Frame& f = stack[i];
    const bool innermost = i + 1 == stack.size();
    if (f.array) {
      p += '[';
      p += std::to_string(f.index);
      p += ']';
    } else {
      const std::string& k = innermost && !last.empty() ? last : f.key;
      if (k.empty()) continue;
      if (!p.empty()) p += '.';
      p += k;
    }
  }
  return p;
}

// A member or element has been read: an error from here on is not inside it.
void member_done(std::vector<Frame>& stack) {
  if (stack.empty()) return;
  if (stack.back().array)
    ++stack.back().index;
  else
    stack.back().key.clear();
}

// Refuses one more level past the limit, naming the outermost member it is inside (the whole
// path would be as long as the nesting).
void check_depth(const std::vector<Frame>& stack) {
  if (stack.size() < kMaxJsonDepth) return;
  const std::vector<Frame> outer(stack.begin(), stack.begin() + 1);
  const std::string at = path_of(outer);
  throw JsonDocumentError((at.empty() ? std::string("the document") : at) +
                              ": nested deeper than " + std::to_string(kMaxJsonDepth) + " levels",
                          at);
}

}  // namespace

json parse_strict_json(std::string_view text) {
  std::vector<Frame> stack;
  const json::parser_callback_t cb = [&](int, json::parse_event_t e, json& v) {
    switch (e) {
      case json::parse_event_t::object_start:
        check_depth(stack);
        stack.push_back({});
        break;
      case json::parse_event_t::array_start:
        check_depth(stack);
        stack.emplace_back().array = true;
        break;
      case json::parse_event_t::key: {
        const std::string k = v.get<std::string>();
        Frame& f = stack.back();
        if (!f.keys.insert(k).second) {
          const std::string p = path_of(stack, k);
          throw JsonDocumentError(p + ": the key appears twice", p);
        }
        f.key = k;
        break;
      }
      case json::parse_event_t::object_end:
      case json::parse_event_t::array_end:
        stack.pop_back();
        member_done(stack);
        break;
      case json::parse_event_t::value:
        member_done(stack);
        break;
    }
    return true;
  };
  try {
    return json::parse(text.begin(), text.end(), cb);
  } catch (const JsonDocumentError&) {
    throw;
  } catch (const json::out_of_range& e) {  // 406: a number past double's range, e.g. 1e999
    const std::string at = path_of(stack);
    throw JsonDocumentError(
        (at.empty() ? "" : at + ": ") + "a number past the range of a double (" + e.what() + ")",
        at);
  } catch (const json::exception& e) {
    // Where the parser stopped: the member or element it was reading ("name" for a name with
    // invalid UTF-8 bytes).
    const std::string at = path_of(stack);
    throw JsonDocumentError((at.empty() ? "" : at + ": ") + "not valid JSON: " + e.what(), at);
  }
}

}  // namespace settler::io
