# Build step: a text file as a C++ string (for docs/openapi.json). -DIN= -DOUT= -DNAME=
file(READ "${IN}" text)
file(WRITE "${OUT}.tmp" "// Generated from ${IN} by embed_file.cmake. Do not edit.\n#include <string>\n\n"
  "namespace settler::web {\n\nconst std::string& ${NAME}() {\n"
  "  static const std::string text = R\"settler_text(${text})settler_text\";\n  return text;\n}\n\n"
  "}  // namespace settler::web\n")
file(COPY_FILE "${OUT}.tmp" "${OUT}" ONLY_IF_DIFFERENT)
