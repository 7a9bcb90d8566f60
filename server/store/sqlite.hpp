#pragma once
// Thin RAII wrappers over the SQLite C API: a connection, a prepared statement, a
// transaction that rolls back unless committed. Errors keep SQLite's own codes.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace rotary::store {

class SqliteError : public std::runtime_error {
 public:
  SqliteError(int code, int extended_code, const std::string& message);
  [[nodiscard]] int code() const { return code_; }                    // primary result code
  [[nodiscard]] int extended_code() const { return extended_code_; }  // e.g. SQLITE_CONSTRAINT_FOREIGNKEY
  [[nodiscard]] bool is_busy() const;
  [[nodiscard]] bool is_constraint() const;
  [[nodiscard]] bool is_disk_full() const;    // SQLITE_FULL: the disk (or its quota) is full
  [[nodiscard]] bool is_cannot_open() const;  // SQLITE_CANTOPEN: often no file descriptor left
  [[nodiscard]] bool is_corrupt() const;      // SQLITE_CORRUPT, SQLITE_NOTADB

 private:
  int code_;
  int extended_code_;
};

class Connection;

class Statement {
 public:
  Statement() = default;
  Statement(Connection& conn, std::string_view sql);
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&& other) noexcept;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement();

  // Parameters are 1-based, as in SQLite.
  Statement& bind(int index, double v);
  Statement& bind(int index, std::int64_t v);
  Statement& bind(int index, int v) { return bind(index, static_cast<std::int64_t>(v)); }
  Statement& bind(int index, std::string_view v);
  Statement& bind(int index, const char* v) { return bind(index, std::string_view(v)); }
  Statement& bind_blob(int index, const void* data, std::size_t size);
  Statement& bind_null(int index);
  template <class T>
  Statement& bind(int index, const std::optional<T>& v) {
    return v ? bind(index, *v) : bind_null(index);
  }
  // The values to parameters 1, 2, … (or first, first + 1, …) in the order given.
  template <class... T>
  Statement& bind_all(const T&... values) {
    return bind_all_from(1, values...);
  }
  template <class... T>
  Statement& bind_all_from(int first, const T&... values) {
    int index = first;
    (bind(index++, values), ...);
    return *this;
  }

  // True while a row is available; false when done. Throws SqliteError.
  bool step();
  // Runs a statement that returns no rows.
  void run();
  void reset();

  // Columns are 0-based, as in SQLite.
  [[nodiscard]] bool is_null(int col) const;
  [[nodiscard]] double get_double(int col) const;
  [[nodiscard]] std::int64_t get_int64(int col) const;
  [[nodiscard]] std::string get_text(int col) const;
  // Valid until the next step or reset.
  [[nodiscard]] std::span<const unsigned char> get_blob(int col) const;
  [[nodiscard]] std::optional<double> get_optional_double(int col) const;
  [[nodiscard]] std::optional<std::int64_t> get_optional_int64(int col) const;
  [[nodiscard]] std::optional<std::string> get_optional_text(int col) const;

 private:
  void check(int rc) const;
  sqlite3* db_ = nullptr;
  sqlite3_stmt* stmt_ = nullptr;
};

// The columns of the current row read in order, each read taking the next column:
// a reader of a SELECT's columns follows its column list instead of counting.
class Row {
 public:
  explicit Row(const Statement& st, int first_column = 0) : st_(st), column_(first_column) {}
  double real() { return st_.get_double(column_++); }
  std::int64_t integer() { return st_.get_int64(column_++); }
  std::string text() { return st_.get_text(column_++); }
  std::optional<double> optional_real() { return st_.get_optional_double(column_++); }
  std::optional<std::int64_t> optional_integer() { return st_.get_optional_int64(column_++); }
  std::optional<std::string> optional_text() { return st_.get_optional_text(column_++); }
  [[nodiscard]] bool next_is_null() const { return st_.is_null(column_); }

 private:
  const Statement& st_;
  int column_;
};

class Connection {
 public:
  enum class Mode { read_write_create, read_only };
  // `path` may be a file name or a SQLite URI ("file:...?mode=memory&cache=shared").
  Connection(const std::string& path, Mode mode);
  Connection(Connection&& other) noexcept;
  Connection& operator=(Connection&& other) noexcept;
  Connection(const Connection&) = delete;
  Connection& operator=(const Connection&) = delete;
  ~Connection();

  void exec(std::string_view sql);
  // A statement kept prepared for the connection's lifetime, reset before it is
  // returned. Not reentrant: asking for the same SQL again resets it, so a statement
  // still being stepped while other code runs (a callback per row) must come from
  // take_cached instead.
  Statement& cached(const std::string& sql);

  // A cached statement lent out whole: while it is lent, the same SQL asked for again
  // gets a statement of its own, so nested use cannot reset it under its holder.
  class Lent {
   public:
    Lent(Connection& c, std::string sql, std::unique_ptr<Statement> st);
    Lent(const Lent&) = delete;
    Lent& operator=(const Lent&) = delete;
    ~Lent();
    Statement& operator*() const { return *st_; }
    Statement* operator->() const { return st_.get(); }

   private:
    Connection& c_;
    std::string sql_;
    std::unique_ptr<Statement> st_;
  };
  Lent take_cached(const std::string& sql);
  // Resets every cached statement, ending any read snapshot one still holds.
  void reset_cached();
  [[nodiscard]] std::int64_t last_insert_rowid() const;
  [[nodiscard]] int changes() const;
  [[nodiscard]] bool in_transaction() const;
  [[nodiscard]] sqlite3* handle() const { return db_; }

 private:
  sqlite3* db_ = nullptr;
  std::unordered_map<std::string, std::unique_ptr<Statement>> cache_;
};

// BEGIN IMMEDIATE on construction; ROLLBACK in the destructor unless commit() ran.
class Transaction {
 public:
  explicit Transaction(Connection& conn);
  Transaction(const Transaction&) = delete;
  Transaction& operator=(const Transaction&) = delete;
  ~Transaction();
  void commit();

 private:
  Connection& conn_;
  bool done_ = false;
};

// A nested unit inside a transaction: released on commit(), rolled back otherwise.
class Savepoint {
 public:
  Savepoint(Connection& conn, std::string name);
  Savepoint(const Savepoint&) = delete;
  Savepoint& operator=(const Savepoint&) = delete;
  ~Savepoint();
  void commit();

 private:
  Connection& conn_;
  std::string name_;
  bool done_ = false;
};

// Every row of a bound statement, each read by `read(statement)`.
template <class Read>
auto all_rows(Statement& st, Read&& read) {
  std::vector<decltype(read(st))> out;
  while (st.step()) out.push_back(read(st));
  return out;
}

// The first row of a bound statement, if there is one.
template <class Read>
auto first_row(Statement& st, Read&& read) -> std::optional<decltype(read(st))> {
  if (!st.step()) return std::nullopt;
  return read(st);
}

[[noreturn]] void throw_sqlite_error(sqlite3* db, int rc, std::string_view context);

}  // namespace rotary::store
