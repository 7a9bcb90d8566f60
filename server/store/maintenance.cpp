#include "server/store/maintenance.hpp"

#include <sqlite3.h>

#include <ctime>
#include <memory>
#include <stdexcept>

#include "server/store/sqlite.hpp"

namespace rotary::store {
namespace {

using Clock = std::chrono::steady_clock;

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace

CheckResult check_database(Connection& c, CheckKind kind) {
  CheckResult r;
  r.kind = kind;
  r.checked_at = utc_now();
  const auto t0 = Clock::now();
  // A damaged file may fail the check itself (SQLITE_CORRUPT): that is a finding too.
  try {
    Statement st(c, kind == CheckKind::quick ? "PRAGMA quick_check(20)" : "PRAGMA integrity_check(20)");
    while (st.step()) {
      const auto line = st.get_text(0);
      if (line != "ok") r.problems.push_back(line);
    }
  } catch (const SqliteError& e) {
    r.problems.emplace_back(e.what());
  }
  r.ok = r.problems.empty();
  r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return r;
}

CheckResult check_database_file(const std::filesystem::path& path, CheckKind kind) {
  try {
    Connection c(path.string(), Connection::Mode::read_only);
    return check_database(c, kind);
  } catch (const SqliteError& e) {
    CheckResult r;
    r.kind = kind;
    r.checked_at = utc_now();
    r.problems.emplace_back(e.what());
    return r;
  }
}

BackupResult backup_database(Connection& source, const std::filesystem::path& target) {
  const auto t0 = Clock::now();
  if (std::filesystem::exists(target)) throw std::runtime_error(target.string() + " exists already");
  Connection dest(target.string(), Connection::Mode::read_write_create);
  using Backup = std::unique_ptr<sqlite3_backup, int (*)(sqlite3_backup*)>;
  Backup b(sqlite3_backup_init(dest.handle(), "main", source.handle(), "main"), sqlite3_backup_finish);
  if (!b) throw_sqlite_error(dest.handle(), sqlite3_errcode(dest.handle()), "backup");
  // A few hundred pages a step, so that the writer is never kept waiting long; a
  // write between steps restarts the copy from a new snapshot (SQLite does that).
  for (;;) {
    const int rc = sqlite3_backup_step(b.get(), 256);
    if (rc == SQLITE_DONE) break;
    if (rc == SQLITE_OK || rc == SQLITE_BUSY || rc == SQLITE_LOCKED) {
      if (rc != SQLITE_OK) sqlite3_sleep(5);
      continue;
    }
    throw_sqlite_error(dest.handle(), rc, "backup step");
  }
  const int rc = sqlite3_backup_finish(b.release());
  if (rc != SQLITE_OK) throw_sqlite_error(dest.handle(), rc, "backup finish");
  BackupResult r;
  r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  std::error_code ec;
  r.bytes = std::filesystem::file_size(target, ec);
  return r;
}

}  // namespace rotary::store
