#include "server/store/sqlite.hpp"

#include <sqlite3.h>

#include <climits>

namespace rotary::store {

SqliteError::SqliteError(int code, int extended_code, const std::string& message)
    : std::runtime_error(message), code_(code), extended_code_(extended_code) {}

bool SqliteError::is_busy() const { return code_ == SQLITE_BUSY || code_ == SQLITE_LOCKED; }
bool SqliteError::is_constraint() const { return code_ == SQLITE_CONSTRAINT; }
bool SqliteError::is_disk_full() const { return code_ == SQLITE_FULL; }
bool SqliteError::is_cannot_open() const { return code_ == SQLITE_CANTOPEN; }
bool SqliteError::is_corrupt() const { return code_ == SQLITE_CORRUPT || code_ == SQLITE_NOTADB; }

void throw_sqlite_error(sqlite3* db, int rc, std::string_view context) {
  const int extended = db != nullptr ? sqlite3_extended_errcode(db) : rc;
  std::string msg(context);
  msg += ": ";
  msg += db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
  msg += " (";
  msg += sqlite3_errstr(rc);
  msg += ", code " + std::to_string(extended) + ")";
  throw SqliteError(rc & 0xff, extended, msg);
}

// ---- Statement ----

Statement::Statement(Connection& conn, std::string_view sql) : db_(conn.handle()) {
  const int rc =
      sqlite3_prepare_v3(db_, sql.data(), static_cast<int>(sql.size()), SQLITE_PREPARE_PERSISTENT, &stmt_, nullptr);
  if (rc != SQLITE_OK) throw_sqlite_error(db_, rc, "prepare '" + std::string(sql.substr(0, 80)) + "'");
}

Statement::Statement(Statement&& other) noexcept : db_(other.db_), stmt_(other.stmt_) { other.stmt_ = nullptr; }

Statement& Statement::operator=(Statement&& other) noexcept {
  if (this != &other) {
    sqlite3_finalize(stmt_);
    db_ = other.db_;
    stmt_ = other.stmt_;
    other.stmt_ = nullptr;
  }
  return *this;
}

Statement::~Statement() { sqlite3_finalize(stmt_); }

void Statement::check(int rc) const {
  if (rc != SQLITE_OK) throw_sqlite_error(db_, rc, "bind");
}

Statement& Statement::bind(int index, double v) {
  check(sqlite3_bind_double(stmt_, index, v));
  return *this;
}

Statement& Statement::bind(int index, std::int64_t v) {
  check(sqlite3_bind_int64(stmt_, index, v));
  return *this;
}

Statement& Statement::bind(int index, std::string_view v) {
  check(sqlite3_bind_text64(stmt_, index, v.data(), v.size(), SQLITE_TRANSIENT, SQLITE_UTF8));
  return *this;
}

Statement& Statement::bind_blob(int index, const void* data, std::size_t size) {
  // SQLite binds a null pointer as NULL, whatever the size: an empty vector's data()
  // may be null, and an empty block is a zero-length BLOB, not a missing one.
  if (size == 0) {
    check(sqlite3_bind_zeroblob(stmt_, index, 0));
    return *this;
  }
  check(sqlite3_bind_blob64(stmt_, index, data, size, SQLITE_TRANSIENT));
  return *this;
}

Statement& Statement::bind_null(int index) {
  check(sqlite3_bind_null(stmt_, index));
  return *this;
}

bool Statement::step() {
  const int rc = sqlite3_step(stmt_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  throw_sqlite_error(db_, rc, std::string("step '") + std::string(sqlite3_sql(stmt_)).substr(0, 80) + "'");
}

void Statement::run() {
  while (step()) {
  }
}

void Statement::reset() {
  sqlite3_reset(stmt_);
  sqlite3_clear_bindings(stmt_);
}

bool Statement::is_null(int col) const { return sqlite3_column_type(stmt_, col) == SQLITE_NULL; }
double Statement::get_double(int col) const { return sqlite3_column_double(stmt_, col); }
std::int64_t Statement::get_int64(int col) const { return sqlite3_column_int64(stmt_, col); }

std::string Statement::get_text(int col) const {
  const auto* p = sqlite3_column_text(stmt_, col);
  const int n = sqlite3_column_bytes(stmt_, col);
  return p == nullptr ? std::string() : std::string(reinterpret_cast<const char*>(p), static_cast<std::size_t>(n));
}

std::span<const unsigned char> Statement::get_blob(int col) const {
  const auto* data = static_cast<const unsigned char*>(sqlite3_column_blob(stmt_, col));
  const auto size = static_cast<std::size_t>(sqlite3_column_bytes(stmt_, col));
  return {data, data ? size : 0};
}

std::optional<double> Statement::get_optional_double(int col) const {
  return is_null(col) ? std::nullopt : std::optional<double>(get_double(col));
}
std::optional<std::int64_t> Statement::get_optional_int64(int col) const {
  return is_null(col) ? std::nullopt : std::optional<std::int64_t>(get_int64(col));
}
std::optional<std::string> Statement::get_optional_text(int col) const {
  return is_null(col) ? std::nullopt : std::optional<std::string>(get_text(col));
}

// ---- Connection ----

Connection::Connection(const std::string& path, Mode mode) {
  const int flags = (mode == Mode::read_only ? SQLITE_OPEN_READONLY : SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE) |
                    SQLITE_OPEN_URI | SQLITE_OPEN_NOMUTEX;
  const int rc = sqlite3_open_v2(path.c_str(), &db_, flags, nullptr);
  if (rc != SQLITE_OK) {
    const int extended = db_ != nullptr ? sqlite3_extended_errcode(db_) : rc;
    const std::string msg =
        "open database '" + path + "': " + (db_ != nullptr ? sqlite3_errmsg(db_) : sqlite3_errstr(rc));
    sqlite3_close_v2(db_);
    db_ = nullptr;
    throw SqliteError(rc & 0xff, extended, msg);
  }
  sqlite3_extended_result_codes(db_, 1);
}

Connection::Connection(Connection&& other) noexcept : db_(other.db_), cache_(std::move(other.cache_)) {
  other.db_ = nullptr;
}

Connection& Connection::operator=(Connection&& other) noexcept {
  if (this != &other) {
    cache_.clear();
    sqlite3_close_v2(db_);
    db_ = other.db_;
    cache_ = std::move(other.cache_);
    other.db_ = nullptr;
  }
  return *this;
}

Connection::~Connection() {
  cache_.clear();  // statements first: they belong to this handle
  sqlite3_close_v2(db_);
}

void Connection::exec(std::string_view sql) {
  char* err = nullptr;
  const std::string text(sql);
  const int rc = sqlite3_exec(db_, text.c_str(), nullptr, nullptr, &err);
  if (rc != SQLITE_OK) {
    const std::string detail = err != nullptr ? err : "";
    sqlite3_free(err);
    throw SqliteError(rc & 0xff, sqlite3_extended_errcode(db_),
                      "exec '" + text.substr(0, 80) + "': " + detail + " (" + sqlite3_errstr(rc) + ")");
  }
}

Statement& Connection::cached(const std::string& sql) {
  auto it = cache_.find(sql);
  if (it == cache_.end()) {
    it = cache_.emplace(sql, std::make_unique<Statement>(*this, sql)).first;
  } else {
    it->second->reset();
  }
  return *it->second;
}

Connection::Lent::Lent(Connection& c, std::string sql, std::unique_ptr<Statement> st)
    : c_(c), sql_(std::move(sql)), st_(std::move(st)) {}

Connection::Lent::~Lent() {
  // Back into the cache, reset so that it holds no read snapshot; if a nested user
  // put one there meanwhile, that one stays and this one is finalized.
  st_->reset();
  c_.cache_.try_emplace(std::move(sql_), std::move(st_));
}

Connection::Lent Connection::take_cached(const std::string& sql) {
  auto node = cache_.extract(sql);
  if (node.empty()) return Lent(*this, sql, std::make_unique<Statement>(*this, sql));
  node.mapped()->reset();
  return Lent(*this, sql, std::move(node.mapped()));
}

void Connection::reset_cached() {
  for (auto& [sql, st] : cache_) st->reset();
}

std::int64_t Connection::last_insert_rowid() const { return sqlite3_last_insert_rowid(db_); }
int Connection::changes() const { return sqlite3_changes(db_); }
bool Connection::in_transaction() const { return sqlite3_get_autocommit(db_) == 0; }

// ---- Transaction, Savepoint ----

Transaction::Transaction(Connection& conn) : conn_(conn) { conn_.exec("BEGIN IMMEDIATE"); }

Transaction::~Transaction() {
  if (!done_ && conn_.in_transaction()) {
    // A failed ROLLBACK leaves nothing better to do in a destructor than to move on;
    // SQLite rolls back a transaction that is never committed when the connection closes.
    sqlite3_exec(conn_.handle(), "ROLLBACK", nullptr, nullptr, nullptr);
  }
}

void Transaction::commit() {
  conn_.exec("COMMIT");
  done_ = true;
}

Savepoint::Savepoint(Connection& conn, std::string name) : conn_(conn), name_(std::move(name)) {
  conn_.exec("SAVEPOINT " + name_);
}

Savepoint::~Savepoint() {
  if (!done_) {
    const std::string sql = "ROLLBACK TO " + name_ + "; RELEASE " + name_;
    sqlite3_exec(conn_.handle(), sql.c_str(), nullptr, nullptr, nullptr);
  }
}

void Savepoint::commit() {
  conn_.exec("RELEASE " + name_);
  done_ = true;
}

}  // namespace rotary::store
