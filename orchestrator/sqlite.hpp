// A thin, RAII face over SQLite's C API: a connection opened in WAL mode with a busy timeout
// and foreign keys on, prepared statements with typed binds and columns, and transactions
// that roll back unless committed. Every error says which database and what SQLite said.
#pragma once

#include <sqlite3.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

namespace settler::orchestrator {

// What to do with a damaged store (said where it is found: at open, at the daemon's start).
inline constexpr const char* kRecoverStore =
    "to recover: stop every settler process on this state, copy the directory aside, then "
    "restore settler.db from a backup, or rebuild it with `sqlite3 settler.db .recover | sqlite3 "
    "recovered.db` (keep settler.db-wal beside settler.db: it holds the latest transactions) and "
    "move recovered.db to settler.db; the job directories are not touched";

class DbError : public std::runtime_error {
 public:
  DbError(const std::string& what, int code) : std::runtime_error(what), code_(code) {}
  int code() const { return code_; }  // SQLite's primary result code

 private:
  int code_;
};

class Db;

class Statement {
 public:
  Statement(Db& db, const char* sql);
  ~Statement();
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  // Binds are 1-based, as in SQL.
  Statement& bind(int i, std::int64_t v);
  Statement& bind(int i, int v) { return bind(i, std::int64_t(v)); }
  Statement& bind(int i, double v);
  Statement& bind(int i, const std::string& v);
  Statement& bind(int i, const char* v) { return bind(i, std::string(v)); }
  Statement& bind_null(int i);
  template <class T>
  Statement& bind(int i, const std::optional<T>& v) {
    return v ? bind(i, *v) : bind_null(i);
  }

  // true while a row is available; false when done. Throws DbError on failure.
  bool step();
  void run() {
    while (step()) {
    }
  }
  void reset();

  // Columns are 0-based, as in SQLite.
  std::int64_t integer(int i) const;
  double real(int i) const;
  std::string text(int i) const;
  bool is_null(int i) const;

 private:
  Db& db_;
  sqlite3_stmt* stmt_ = nullptr;
};

class Db {
 public:
  // Opens (creating if asked) the database file. WAL mode, busy timeout, foreign keys on.
  // A file that is not a database, or a directory that cannot be written, is a DbError naming
  // the path.
  explicit Db(const std::filesystem::path& path, bool create = true, int busy_timeout_ms = 5000);
  ~Db();
  Db(const Db&) = delete;
  Db& operator=(const Db&) = delete;

  void exec(const std::string& sql);  // statements without results (migrations, pragmas)
  std::int64_t last_insert_id() const;
  int changes() const;
  sqlite3* handle() { return db_; }
  const std::filesystem::path& path() const { return path_; }

  // Throws DbError("<path>: <context>: <sqlite message>") for a failed call.
  [[noreturn]] void fail(int code, const std::string& context) const;

 private:
  sqlite3* db_ = nullptr;
  std::filesystem::path path_;
};

// BEGIN IMMEDIATE ... COMMIT; rolls back in the destructor unless commit() was called, so an
// exception half-way leaves no partial rows.
class Transaction {
 public:
  explicit Transaction(Db& db);
  ~Transaction();
  void commit();

 private:
  Db& db_;
  bool done_ = false;
};

}  // namespace settler::orchestrator
