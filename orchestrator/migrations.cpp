// Migration runner (see migrations.hpp).
#include "migrations.hpp"

#include <fmt/format.h>

namespace settler::orchestrator {

int schema_version(Db& db) {
  Statement s(db, "PRAGMA user_version");
  return s.step() ? int(s.integer(0)) : 0;
}

int latest_schema_version() {
  return migrations().empty() ? 0 : migrations().back().version;
}

int migrate(Db& db, int target) {
  if (target < 0) target = latest_schema_version();
  const int current = schema_version(db);
  if (current > latest_schema_version())
    throw DbError(fmt::format("{}: the database is at schema version {}, newer than this settler "
                              "knows ({}); use a newer settler",
                              db.path().string(), current, latest_schema_version()),
                  SQLITE_ERROR);
  int ran = 0;
  for (const auto& m : migrations()) {
    if (m.version <= current || m.version > target) continue;
    Transaction t(db);
    try {
      db.exec(m.sql);
      db.exec(fmt::format("PRAGMA user_version = {}", m.version));
    } catch (const DbError& e) {
      throw DbError(fmt::format("migration {} ({}): {}", m.version, m.name, e.what()), e.code());
    }
    t.commit();
    ++ran;
  }
  return ran;
}

}  // namespace settler::orchestrator
