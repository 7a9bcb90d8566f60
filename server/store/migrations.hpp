#pragma once
// Applies the embedded schema migrations in order, each inside its own transaction,
// and keeps the version in the database (PRAGMA user_version and schema_migration).
#include <span>
#include <stdexcept>

#include "embed/embedded_file.hpp"
#include "server/store/sqlite.hpp"

namespace rotary::store {

class SchemaError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct MigrationResult {
  int version_before = 0;
  int version_after = 0;
};

// Files must be named NNNN_name.sql and numbered 1, 2, 3… without gaps. Throws
// SchemaError when the database is newer than the binary or was migrated by files
// with other names (a different build), SqliteError when a migration fails (that
// migration is rolled back; earlier ones stay).
MigrationResult apply_migrations(Connection& conn, std::span<const EmbeddedFile> files);

// The version stored in the database (0 for a new one).
int schema_version(Connection& conn);

}  // namespace rotary::store
