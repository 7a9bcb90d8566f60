#include "server/store/migrations.hpp"

#include <charconv>
#include <string>
#include <vector>

namespace rotary::store {
namespace {

struct Migration {
  int version = 0;
  std::string name;
  std::string_view sql;
};

std::vector<Migration> ordered(std::span<const EmbeddedFile> files) {
  std::vector<Migration> out;
  for (const auto& f : files) {
    const std::string_view name = f.name;
    int version = 0;
    const auto res = std::from_chars(name.data(), name.data() + std::min<std::size_t>(4, name.size()), version);
    if (name.size() < 10 || res.ptr != name.data() + 4 || name[4] != '_' || !name.ends_with(".sql")) {
      throw SchemaError("migration file '" + std::string(name) + "' is not named NNNN_name.sql");
    }
    out.push_back({version, std::string(name), f.content});
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    if (out[i].version != static_cast<int>(i) + 1) {
      throw SchemaError("migrations must be numbered 1, 2, 3… in order; found '" + out[i].name + "' at position " +
                        std::to_string(i + 1));
    }
  }
  return out;
}

}  // namespace

int schema_version(Connection& conn) {
  Statement st(conn, "PRAGMA user_version");
  return st.step() ? static_cast<int>(st.get_int64(0)) : 0;
}

MigrationResult apply_migrations(Connection& conn, std::span<const EmbeddedFile> files) {
  const std::vector<Migration> migrations = ordered(files);
  MigrationResult result;
  result.version_before = schema_version(conn);
  const int known = static_cast<int>(migrations.size());
  if (result.version_before > known) {
    throw SchemaError("the database has schema version " + std::to_string(result.version_before) +
                      ", newer than this rotaryd knows (" + std::to_string(known) +
                      "); run a newer rotaryd or restore a backup made for this version");
  }
  conn.exec(
      "CREATE TABLE IF NOT EXISTS schema_migration ("
      " version INTEGER PRIMARY KEY, name TEXT NOT NULL,"
      " applied_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%fZ', 'now')))");
  {
    Statement st(conn, "SELECT version, name FROM schema_migration ORDER BY version");
    while (st.step()) {
      const auto v = st.get_int64(0);
      const std::string name = st.get_text(1);
      if (v >= 1 && v <= known && migrations[static_cast<std::size_t>(v - 1)].name != name) {
        throw SchemaError("schema version " + std::to_string(v) + " was applied from '" + name +
                          "' but this rotaryd has '" + migrations[static_cast<std::size_t>(v - 1)].name +
                          "': the database belongs to a different build");
      }
    }
  }
  for (const auto& m : migrations) {
    if (m.version <= result.version_before) continue;
    Transaction tx(conn);
    try {
      conn.exec(m.sql);
    } catch (const SqliteError& e) {
      throw SqliteError(e.code(), e.extended_code(), "migration " + m.name + ": " + e.what());
    }
    Statement ins(conn, "INSERT INTO schema_migration(version, name) VALUES (?, ?)");
    ins.bind(1, m.version).bind(2, m.name).run();
    conn.exec("PRAGMA user_version = " + std::to_string(m.version));
    tx.commit();
  }
  result.version_after = schema_version(conn);
  return result;
}

}  // namespace rotary::store
