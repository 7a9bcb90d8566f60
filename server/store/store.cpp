#include "server/store/store.hpp"

#include <sqlite3.h>
#include <filesystem>

#include <atomic>

#include "schema/migrations.hpp"
#include "server/store/migrations.hpp"

namespace rotary::store {
namespace {

// An in-memory database that several connections of this process share through
// SQLite's memdb VFS. Unlike shared-cache mode it uses ordinary file locking, so a
// reader meeting the writer waits (busy timeout) instead of failing with "locked".
// Replaces SQLite's automatic checkpoint, which would run inside COMMIT while
// readers still hold the snapshots they are about to give up; the writer
// checkpoints after the commit instead (Store::checkpoint_if_due).
int note_wal_size(void* pages, sqlite3*, const char*, int wal_pages) {
  *static_cast<int*>(pages) = wal_pages;
  return SQLITE_OK;
}

std::string memory_uri() {
  static std::atomic<unsigned> counter{0};
  return "file:/rotary-memory-" + std::to_string(counter.fetch_add(1)) + "?vfs=memdb";
}

}  // namespace

Store::Store(StoreOptions options) : options_(std::move(options)) {
  uri_ = options_.path == ":memory:" ? memory_uri() : options_.path;
  writer_ = open_connection(true);
  {
    Statement mode(*writer_, "PRAGMA journal_mode");
    reuse_snapshots_ = mode.step() && mode.get_text(0) == "wal";
  }
  if (reuse_snapshots_) {
    sqlite3_wal_hook(writer_->handle(), note_wal_size, &wal_pages_);
  }
  const MigrationResult m = apply_migrations(*writer_, schema::migration_files());
  schema_version_before_ = m.version_before;
  schema_version_ = m.version_after;
  writer_thread_ = std::thread([this] { writer_loop(); });
}

Store::~Store() { stop(); }

std::unique_ptr<Connection> Store::open_connection(bool writer) const {
  auto conn = std::make_unique<Connection>(uri_, Connection::Mode::read_write_create);
  sqlite3_busy_timeout(conn->handle(), static_cast<int>(options_.busy_timeout.count()));
  conn->exec("PRAGMA foreign_keys = ON");
  if (writer) {
    // WAL lets readers run beside the writer; FULL makes each commit durable on return.
    conn->exec("PRAGMA journal_mode = WAL");
    conn->exec("PRAGMA synchronous = FULL");
  } else {
    conn->exec("PRAGMA query_only = ON");
  }
  return conn;
}

std::unique_ptr<Connection> Store::open_reader() const {
  if (stopping_.load()) throw StoreStopped();
  return open_connection(false);
}

void Store::submit(std::unique_ptr<Job> job) {
  {
    std::lock_guard lock(queue_mutex_);
    if (stopping_) {
      job->failed(std::make_exception_ptr(StoreStopped()));
      return;
    }
    queue_.push_back(std::move(job));
  }
  queue_cv_.notify_one();
}

void Store::writer_loop() {
  std::vector<std::unique_ptr<Job>> batch;
  for (;;) {
    {
      std::unique_lock lock(queue_mutex_);
      queue_cv_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping, and everything queued has been written
      while (!queue_.empty() && batch.size() < options_.max_batch) {
        batch.push_back(std::move(queue_.front()));
        queue_.pop_front();
      }
    }
    run_batch(batch);
    batch.clear();
  }
}

void Store::run_batch(std::vector<std::unique_ptr<Job>>& batch) {
  enum class Verdict { pending, ran, failed };
  std::vector<Verdict> verdict(batch.size(), Verdict::pending);
  try {
    Transaction tx(*writer_);
    for (std::size_t i = 0; i < batch.size(); ++i) {
      Savepoint sp(*writer_, "job");
      try {
        batch[i]->run(*writer_);
        sp.commit();
        verdict[i] = Verdict::ran;
      } catch (...) {
        verdict[i] = Verdict::failed;  // the savepoint rolls back this job alone
        batch[i]->failed(std::current_exception());
      }
      if (!writer_->in_transaction()) {
        // Some errors (disk full, I/O) make SQLite roll back the whole transaction:
        // the jobs before this one are undone too, and the rest must not run
        // outside a transaction.
        throw SqliteError(SQLITE_ABORT, SQLITE_ABORT, "the batch transaction was rolled back by SQLite");
      }
    }
    writer_->reset_cached();  // no statement may hold the transaction open at COMMIT
    tx.commit();
    // Readers compare generations: any snapshot from before now is old.
    generation_.fetch_add(1, std::memory_order_release);
  } catch (...) {
    // BEGIN, a savepoint or COMMIT failed, or SQLite rolled the transaction back:
    // nothing of the batch is stored.
    for (std::size_t i = 0; i < batch.size(); ++i) {
      if (verdict[i] != Verdict::failed) batch[i]->failed(std::current_exception());
    }
    if (writer_->in_transaction()) {
      sqlite3_exec(writer_->handle(), "ROLLBACK", nullptr, nullptr, nullptr);
    }
    return;
  }
  if (reuse_snapshots_) release_idle_snapshots();
  for (std::size_t i = 0; i < batch.size(); ++i) {
    if (verdict[i] == Verdict::ran) batch[i]->committed();
  }
  if (reuse_snapshots_) checkpoint_if_due();
}

// SQLite's own threshold (1000 pages) for a passive checkpoint. Under steady reads,
// kept snapshots could leave the log no moment to start over from its beginning, so
// past 4000 pages readers stop keeping them (they read as SQLite's readers usually
// do, a transaction per read) until the log has started over.
void Store::checkpoint_if_due() {
  constexpr int passive_pages = 1000;
  constexpr int pause_reuse_pages = 4000;
  if (wal_pages_ < passive_pages) {
    reuse_paused_.store(false, std::memory_order_relaxed);
    return;
  }
  if (wal_pages_ >= pause_reuse_pages && !reuse_paused_.exchange(true)) {
    generation_.fetch_add(1, std::memory_order_release);
    release_idle_snapshots();
  }
  int log_frames = 0;
  int checkpointed = 0;
  sqlite3_wal_checkpoint_v2(writer_->handle(), nullptr, SQLITE_CHECKPOINT_PASSIVE, &log_frames, &checkpointed);
}

void Store::end_snapshot(Reader& r) const {
  if (r.snapshot_generation && r.conn->in_transaction()) {
    r.conn->reset_cached();
    r.conn->cached("COMMIT").run();
  }
  r.snapshot_generation.reset();
}

Store::ReaderLease::ReaderLease(Store& store, Reader reader)
    : store_(store), reader_(std::move(reader)), exceptions_at_start_(std::uncaught_exceptions()) {
  ++store_.leased_readers_;
  const std::uint64_t now = store_.generation_.load(std::memory_order_acquire);
  if (reader_.snapshot_generation && *reader_.snapshot_generation != now) store_.end_snapshot(reader_);
  if (store_.reuse_snapshots_ && !store_.reuse_paused_.load(std::memory_order_relaxed) &&
      !reader_.snapshot_generation) {
    // The generation is read before the snapshot is taken (at the first SELECT), so
    // a commit in between makes the snapshot newer than recorded, never older.
    reader_.conn->cached("BEGIN").run();
    reader_.snapshot_generation = now;
  }
}

Store::ReaderLease::~ReaderLease() {
  --store_.leased_readers_;
  try {
    reader_.conn->reset_cached();
    const bool failed = std::uncaught_exceptions() > exceptions_at_start_;
    const bool stale = reader_.snapshot_generation &&
                       *reader_.snapshot_generation != store_.generation_.load(std::memory_order_acquire);
    if (failed || stale || !store_.reuse_snapshots_ || store_.reuse_paused_.load(std::memory_order_relaxed)) {
      store_.end_snapshot(reader_);
    }
    std::lock_guard lock(store_.readers_mutex_);
    // Beyond the pool's size the connection is closed here: a burst leaves nothing behind.
    if (store_.idle_readers_.size() < store_.options_.max_idle_readers) {
      store_.idle_readers_.push_back(std::move(reader_));
    }
  } catch (...) {
    // A reader that cannot end its transaction (or be put back) is dropped.
  }
}

Store::ReaderLease Store::lease_reader() {
  {
    std::lock_guard lock(readers_mutex_);
    if (stopping_.load()) throw StoreStopped();
    if (!idle_readers_.empty()) {
      Reader r = std::move(idle_readers_.back());
      idle_readers_.pop_back();
      return ReaderLease(*this, std::move(r));
    }
  }
  return ReaderLease(*this, Reader{open_connection(false), std::nullopt});
}

std::optional<std::uintmax_t> Store::disk_free_bytes() const {
  if (options_.path == ":memory:") return std::nullopt;
  std::error_code ec;
  const auto dir = std::filesystem::absolute(options_.path, ec).parent_path();
  const auto space = std::filesystem::space(dir, ec);
  if (ec) return std::nullopt;
  return space.available;
}

CheckResult Store::check(CheckKind kind) {
  auto conn = open_reader();
  auto r = check_database(*conn, kind);
  std::lock_guard lock(check_mutex_);
  last_check_ = r;
  return r;
}

std::optional<CheckResult> Store::last_check() const {
  std::lock_guard lock(check_mutex_);
  return last_check_;
}

BackupResult Store::backup(const std::filesystem::path& target) const {
  auto conn = open_reader();
  return backup_database(*conn, target);
}

Store::ReaderCounts Store::reader_counts() {
  std::lock_guard lock(readers_mutex_);
  return {idle_readers_.size(), leased_readers_.load()};
}

// After a commit, idle readers let go of their old snapshots so that the WAL can be
// checkpointed and restarted; readers in use do so when they are next leased.
void Store::release_idle_snapshots() {
  std::lock_guard lock(readers_mutex_);
  for (auto it = idle_readers_.begin(); it != idle_readers_.end();) {
    try {
      end_snapshot(*it);
      ++it;
    } catch (const std::exception&) {
      it = idle_readers_.erase(it);
    }
  }
}

void Store::stop() {
  {
    std::lock_guard lock(queue_mutex_);
    stopping_ = true;
  }
  queue_cv_.notify_all();
  if (writer_thread_.joinable()) writer_thread_.join();
  {
    std::lock_guard lock(readers_mutex_);
    idle_readers_.clear();
  }
  // The last connection to close checkpoints the WAL into the main file.
  writer_.reset();
}

}  // namespace rotary::store
