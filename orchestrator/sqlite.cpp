// SQLite connection, statements and transactions (see sqlite.hpp).
#include "sqlite.hpp"

#include <fmt/format.h>

namespace settler::orchestrator {

namespace {

// What SQLite's terse messages usually mean for a user of settler.
std::string hint(int code) {
  switch (code & 0xff) {
    case SQLITE_FULL:
    case SQLITE_IOERR:
      return " (is the disk full, or a file-size limit reached?)";
    case SQLITE_READONLY:
    case SQLITE_CANTOPEN:
      return " (is the state directory read-only or missing?)";
    case SQLITE_NOTADB:
    case SQLITE_CORRUPT:
      return std::string(" (the file is damaged or not a settler database; ") + kRecoverStore +
             "; or use another --state)";
    case SQLITE_BUSY:
      return " (another process holds the database for too long)";
    default:
      return "";
  }
}

}  // namespace

Db::Db(const std::filesystem::path& path, bool create, int busy_timeout_ms) : path_(path) {
  const int flags = SQLITE_OPEN_READWRITE | (create ? SQLITE_OPEN_CREATE : 0) | SQLITE_OPEN_NOMUTEX;
  const int rc = sqlite3_open_v2(path.c_str(), &db_, flags, nullptr);
  if (rc != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close(db_);
    db_ = nullptr;
    throw DbError(fmt::format("{}: cannot open the database: {}{}", path.string(), msg, hint(rc)),
                  rc & 0xff);
  }
  sqlite3_extended_result_codes(db_, 1);
  sqlite3_busy_timeout(db_, busy_timeout_ms);
  try {
    // The first statement that reads the file: a file that is not a database fails here.
    exec("PRAGMA journal_mode = WAL");
    exec("PRAGMA foreign_keys = ON");
    exec("PRAGMA synchronous = NORMAL");  // WAL: durable at checkpoints, never corrupt
  } catch (...) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

Db::~Db() {
  sqlite3_close(db_);
}

void Db::fail(int code, const std::string& context) const {
  throw DbError(
      fmt::format("{}: {}: {}{}", path_.string(), context, sqlite3_errmsg(db_), hint(code)),
      code & 0xff);
}

void Db::exec(const std::string& sql) {
  char* err = nullptr;
  const int rc = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &err);
  if (rc != SQLITE_OK) {
    const std::string msg = err ? err : sqlite3_errstr(rc);
    sqlite3_free(err);
    throw DbError(fmt::format("{}: {}{}", path_.string(), msg, hint(rc)), rc & 0xff);
  }
}

std::int64_t Db::last_insert_id() const {
  return sqlite3_last_insert_rowid(db_);
}

int Db::changes() const {
  return sqlite3_changes(db_);
}

Statement::Statement(Db& db, const char* sql) : db_(db) {
  const int rc = sqlite3_prepare_v2(db.handle(), sql, -1, &stmt_, nullptr);
  if (rc != SQLITE_OK) db.fail(rc, fmt::format("preparing '{:.60}'", sql));
}

Statement::~Statement() {
  sqlite3_finalize(stmt_);
}

Statement& Statement::bind(int i, std::int64_t v) {
  if (const int rc = sqlite3_bind_int64(stmt_, i, v); rc != SQLITE_OK) db_.fail(rc, "bind");
  return *this;
}

Statement& Statement::bind(int i, double v) {
  if (const int rc = sqlite3_bind_double(stmt_, i, v); rc != SQLITE_OK) db_.fail(rc, "bind");
  return *this;
}

Statement& Statement::bind(int i, const std::string& v) {
  if (const int rc = sqlite3_bind_text(stmt_, i, v.data(), int(v.size()), SQLITE_TRANSIENT);
      rc != SQLITE_OK)
    db_.fail(rc, "bind");
  return *this;
}

Statement& Statement::bind_null(int i) {
  if (const int rc = sqlite3_bind_null(stmt_, i); rc != SQLITE_OK) db_.fail(rc, "bind");
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  const std::string sql = sqlite3_sql(stmt_);
  sqlite3_reset(stmt_);
  db_.fail(rc, fmt::format("'{:.60}'", sql));
}

void Statement::reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

std::int64_t Statement::integer(int i) const {
  return sqlite3_column_int64(stmt_, i);
}

double Statement::real(int i) const {
  return sqlite3_column_double(stmt_, i);
}

std::string Statement::text(int i) const {
  const auto* p = sqlite3_column_text(stmt_, i);
  return p ? std::string(reinterpret_cast<const char*>(p),
                         std::size_t(sqlite3_column_bytes(stmt_, i)))
           : std::string();
}

bool Statement::is_null(int i) const {
  return sqlite3_column_type(stmt_, i) == SQLITE_NULL;
}

Transaction::Transaction(Db& db) : db_(db) {
  db_.exec("BEGIN IMMEDIATE");
}

Transaction::~Transaction() {
  if (!done_) {
    try {
      db_.exec("ROLLBACK");
    } catch (...) {  // nothing to do: the connection rolls back on close
    }
  }
}

void Transaction::commit() {
  db_.exec("COMMIT");
  done_ = true;
}

}  // namespace settler::orchestrator
