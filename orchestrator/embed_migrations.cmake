# Build step: turns schema/migrations/NNN_name.sql into a C++ table (migrations_data.cpp), so the
# settler binary carries its migrations and runs from anywhere. Invoked with -DOUT= -DFILES=
# (FILES separated by '|').
string(REPLACE "|" ";" files "${FILES}")
list(SORT files)
set(body "")
foreach(f IN LISTS files)
  get_filename_component(name "${f}" NAME_WE)
  string(REGEX MATCH "^[0-9]+" version "${name}")
  if(NOT version)
    message(FATAL_ERROR "${f}: a migration's name must start with its version number")
  endif()
  math(EXPR version "${version}")
  file(READ "${f}" sql)
  string(APPEND body "    {${version}, \"${name}\", R\"settler_sql(${sql})settler_sql\"},\n")
endforeach()
file(WRITE "${OUT}.tmp" "// Generated from schema/migrations by embed_migrations.cmake. Do not edit.\n"
  "#include \"migrations.hpp\"\n\nnamespace settler::orchestrator {\n\n"
  "const std::vector<Migration>& migrations() {\n  static const std::vector<Migration> all{\n"
  "${body}  };\n  return all;\n}\n\n}  // namespace settler::orchestrator\n")
file(COPY_FILE "${OUT}.tmp" "${OUT}" ONLY_IF_DIFFERENT)
