# Build step: turns schema/reference/paper-diagram.json into a C++ string (paper_reference.cpp),
# so `settler diagram --compare paper` works from anywhere. Invoked with -DOUT= -DIN=.
file(READ "${IN}" text)
file(WRITE "${OUT}.tmp" "// Generated from schema/reference/paper-diagram.json by embed_reference.cmake.\n"
  "#include \"compare.hpp\"\n\nnamespace settler::orchestrator {\n\n"
  "const char* paper_reference_text() {\n  return R\"settler_json(${text})settler_json\";\n}\n\n"
  "}  // namespace settler::orchestrator\n")
file(COPY_FILE "${OUT}.tmp" "${OUT}" ONLY_IF_DIFFERENT)
