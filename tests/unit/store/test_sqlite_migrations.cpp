#include <gtest/gtest.h>
#include <sqlite3.h>

#include "schema/migrations.hpp"
#include "server/store/migrations.hpp"
#include "server/store/sqlite.hpp"

using namespace rotary::store;
using rotary::EmbeddedFile;

namespace {

Connection memory() { return Connection(":memory:", Connection::Mode::read_write_create); }

std::int64_t scalar(Connection& c, const std::string& sql) {
  Statement st(c, sql);
  return st.step() ? st.get_int64(0) : -1;
}

}  // namespace

TEST(Migrations, AFreshDatabaseGetsEveryMigrationInOrder) {
  auto c = memory();
  const auto files = rotary::schema::migration_files();
  const auto r = apply_migrations(c, files);
  EXPECT_EQ(r.version_before, 0);
  EXPECT_EQ(r.version_after, static_cast<int>(files.size()));
  EXPECT_EQ(schema_version(c), static_cast<int>(files.size()));
  EXPECT_EQ(scalar(c, "SELECT count(*) FROM schema_migration"), static_cast<std::int64_t>(files.size()));
  for (const char* table :
       {"aircraft", "mass_case", "configuration", "dataset", "test_point", "api_token", "audit_log"}) {
    EXPECT_EQ(scalar(c, std::string("SELECT count(*) FROM sqlite_schema WHERE type='table' AND name='") + table + "'"),
              1)
        << table;
  }
}

TEST(Migrations, ApplyingAgainChangesNothing) {
  auto c = memory();
  apply_migrations(c, rotary::schema::migration_files());
  c.exec("INSERT INTO aircraft(name, span_m, area_m2, chord_m, mrc_x_frac_chord) VALUES ('a', 1, 1, 1, 0.25)");
  const auto r = apply_migrations(c, rotary::schema::migration_files());
  EXPECT_EQ(r.version_before, r.version_after);
  EXPECT_EQ(scalar(c, "SELECT count(*) FROM aircraft"), 1);
}

TEST(Migrations, ADatabaseNewerThanTheBinaryIsRefused) {
  auto c = memory();
  apply_migrations(c, rotary::schema::migration_files());
  c.exec("PRAGMA user_version = 999");
  try {
    apply_migrations(c, rotary::schema::migration_files());
    FAIL() << "expected SchemaError";
  } catch (const SchemaError& e) {
    EXPECT_NE(std::string(e.what()).find("newer"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("999"), std::string::npos) << e.what();
  }
}

TEST(Migrations, AFailingMigrationRollsBackAloneAndKeepsEarlierOnes) {
  const std::array<EmbeddedFile, 2> files{
      {{"0001_first.sql", "CREATE TABLE t1(x INTEGER);"},
       {"0002_broken.sql", "CREATE TABLE t2(y INTEGER); INSERT INTO nowhere VALUES(1);"}}};
  auto c = memory();
  try {
    apply_migrations(c, files);
    FAIL() << "expected SqliteError";
  } catch (const SqliteError& e) {
    EXPECT_EQ(e.code(), SQLITE_ERROR);
    EXPECT_NE(std::string(e.what()).find("0002_broken.sql"), std::string::npos) << e.what();
  }
  EXPECT_EQ(schema_version(c), 1);
  EXPECT_EQ(scalar(c, "SELECT count(*) FROM sqlite_schema WHERE name='t1'"), 1);
  EXPECT_EQ(scalar(c, "SELECT count(*) FROM sqlite_schema WHERE name='t2'"), 0);
}

TEST(Migrations, MisnamedOrGappedFilesAreRejected) {
  auto c = memory();
  const std::array<EmbeddedFile, 1> bad_name{{{"first.sql", "SELECT 1;"}}};
  EXPECT_THROW(apply_migrations(c, bad_name), SchemaError);
  const std::array<EmbeddedFile, 2> gap{{{"0001_a.sql", "SELECT 1;"}, {"0003_c.sql", "SELECT 1;"}}};
  EXPECT_THROW(apply_migrations(c, gap), SchemaError);
}

TEST(Migrations, ADatabaseFromAnotherBuildIsRefused) {
  auto c = memory();
  const std::array<EmbeddedFile, 1> ours{{{"0001_ours.sql", "CREATE TABLE t(x);"}}};
  const std::array<EmbeddedFile, 1> theirs{{{"0001_theirs.sql", "CREATE TABLE t(x);"}}};
  apply_migrations(c, theirs);
  EXPECT_THROW(apply_migrations(c, ours), SchemaError);
}

TEST(Sqlite, TransactionRollsBackUnlessCommitted) {
  auto c = memory();
  c.exec("CREATE TABLE t(x INTEGER)");
  {
    Transaction tx(c);
    c.exec("INSERT INTO t VALUES (1)");
  }
  EXPECT_EQ(scalar(c, "SELECT count(*) FROM t"), 0);
  {
    Transaction tx(c);
    c.exec("INSERT INTO t VALUES (2)");
    tx.commit();
  }
  EXPECT_EQ(scalar(c, "SELECT count(*) FROM t"), 1);
}

TEST(Sqlite, SavepointUndoesOnlyItsOwnWork) {
  auto c = memory();
  c.exec("CREATE TABLE t(x INTEGER)");
  Transaction tx(c);
  c.exec("INSERT INTO t VALUES (1)");
  {
    Savepoint sp(c, "inner");
    c.exec("INSERT INTO t VALUES (2)");
  }
  tx.commit();
  EXPECT_EQ(scalar(c, "SELECT sum(x) FROM t"), 1);
}

TEST(Sqlite, ErrorsKeepSqlitesExtendedCodes) {
  auto c = memory();
  c.exec("PRAGMA foreign_keys = ON");
  c.exec("CREATE TABLE p(id INTEGER PRIMARY KEY); CREATE TABLE k(p INTEGER REFERENCES p(id), u TEXT UNIQUE)");
  try {
    c.exec("INSERT INTO k VALUES (7, 'a')");
    FAIL();
  } catch (const SqliteError& e) {
    EXPECT_TRUE(e.is_constraint());
    EXPECT_EQ(e.extended_code(), SQLITE_CONSTRAINT_FOREIGNKEY);
  }
  c.exec("INSERT INTO p VALUES (7); INSERT INTO k VALUES (7, 'a')");
  Statement st(c, "INSERT INTO k VALUES (?, ?)");
  st.bind(1, std::int64_t{7}).bind(2, "a");
  try {
    st.run();
    FAIL();
  } catch (const SqliteError& e) {
    EXPECT_EQ(e.extended_code(), SQLITE_CONSTRAINT_UNIQUE);
  }
  EXPECT_THROW(Statement(c, "SELECT * FROM missing"), SqliteError);
}

TEST(Sqlite, BindsAndReadsEveryType) {
  auto c = memory();
  c.exec("CREATE TABLE t(d REAL, i INTEGER, s TEXT, n REAL)");
  Statement ins(c, "INSERT INTO t VALUES (?, ?, ?, ?)");
  ins.bind(1, 0.1).bind(2, std::int64_t{1} << 40).bind(3, std::string_view("héllo")).bind(4, std::optional<double>{});
  ins.run();
  Statement sel(c, "SELECT d, i, s, n FROM t");
  ASSERT_TRUE(sel.step());
  EXPECT_EQ(sel.get_double(0), 0.1);
  EXPECT_EQ(sel.get_int64(1), std::int64_t{1} << 40);
  EXPECT_EQ(sel.get_text(2), "héllo");
  EXPECT_FALSE(sel.get_optional_double(3).has_value());
  EXPECT_FALSE(sel.step());
}

// An empty block (a vector whose data() is null) is a zero-length BLOB: SQLite would
// bind a null pointer as NULL and a NOT NULL column would refuse it.
TEST(Sqlite, AnEmptyBlobIsNotNull) {
  auto c = memory();
  c.exec("CREATE TABLE t(b BLOB NOT NULL)");
  const std::vector<std::uint8_t> empty;
  Statement ins(c, "INSERT INTO t VALUES (?)");
  ins.bind_blob(1, empty.data(), empty.size()).run();
  Statement sel(c, "SELECT typeof(b), length(b) FROM t");
  ASSERT_TRUE(sel.step());
  EXPECT_EQ(sel.get_text(0), "blob");
  EXPECT_EQ(sel.get_int64(1), 0);
}
