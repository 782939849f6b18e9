// The error every layer throws for input it refuses: it carries the refused field's JSON path
// (e.g. "fidelity.deq", "bodies[1].velocity"; empty for the document as a whole) and a kind, so
// that the web layer picks its HTTP status from the kind, and shows the field, without reading
// the message. The message is "FIELD: what" (or "what" alone), as the CLI prints it.
// It is a std::invalid_argument, so callers that only want the message need not know of it.
#pragma once

#include <stdexcept>
#include <string>

namespace settler {

enum class ErrorKind {
  invalid,    // the input is wrong as written (HTTP 400)
  conflict,   // it clashes with what exists (a campaign of that name: 409)
  not_found,  // it names something there is not (404)
  too_large,  // it asks for more than a limit allows (413)
  unfit,      // well formed, but this machine cannot run it (its memory: 422)
};

class FieldError : public std::invalid_argument {
 public:
  // `document` names the document in the message only ("sweep" gives "sweep.name: ..." and,
  // with no field, "sweep: ..."); `field` is the path inside it.
  FieldError(std::string field, const std::string& what, ErrorKind kind = ErrorKind::invalid,
             const std::string& document = "")
      : std::invalid_argument(message(document, field, what)),
        field_(std::move(field)),
        kind_(kind) {}

  const std::string& field() const { return field_; }
  ErrorKind kind() const { return kind_; }

 private:
  static std::string message(const std::string& document, const std::string& field,
                             const std::string& what) {
    std::string where = document;
    if (!field.empty()) where += (where.empty() ? "" : ".") + field;
    return where.empty() ? what : where + ": " + what;
  }
  std::string field_;
  ErrorKind kind_;
};

}  // namespace settler
