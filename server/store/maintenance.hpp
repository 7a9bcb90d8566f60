#pragma once
// The database's upkeep: checking it for damage, and copying it whole while the
// daemon goes on (SQLite's online backup API: the copy is one consistent snapshot,
// and writers are not held up for longer than a step).
#include <chrono>
#include <filesystem>
#include <string>
#include <vector>

#include "server/store/store_fwd.hpp"

namespace rotary::store {

enum class CheckKind { quick, full };  // PRAGMA quick_check, PRAGMA integrity_check

struct CheckResult {
  CheckKind kind = CheckKind::quick;
  bool ok = false;
  std::vector<std::string> problems;  // SQLite's messages, at most 20
  double seconds = 0.0;
  std::string checked_at;  // UTC
};

// Checks the database a connection is open on.
CheckResult check_database(Connection& c, CheckKind kind);
// Checks the database file at `path`, opened read-only (it need not be the daemon's).
CheckResult check_database_file(const std::filesystem::path& path, CheckKind kind);

struct BackupResult {
  std::uintmax_t bytes = 0;
  double seconds = 0.0;
};

// A consistent copy of the database behind `source` into `target` (a new file).
BackupResult backup_database(Connection& source, const std::filesystem::path& target);

}  // namespace rotary::store
