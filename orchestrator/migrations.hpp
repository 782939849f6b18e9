// Schema migrations: the SQL files of schema/migrations (compiled into the binary), applied in
// order at start, each in its own transaction with the version recorded (PRAGMA user_version),
// so a database from any earlier version is brought up to date and one from a newer settler is
// refused rather than misread.
#pragma once

#include <string>
#include <vector>

#include "sqlite.hpp"

namespace settler::orchestrator {

struct Migration {
  int version;
  const char* name;
  const char* sql;
};

const std::vector<Migration>& migrations();  // generated, in version order

int schema_version(Db& db);
int latest_schema_version();

// Applies the pending migrations up to `target` (default: all); returns how many ran.
int migrate(Db& db, int target = -1);

}  // namespace settler::orchestrator
