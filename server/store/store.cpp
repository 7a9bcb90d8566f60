#include "server/store/store.hpp"

#include <sqlite3.h>

#include <atomic>

#include "schema/migrations.hpp"
#include "server/store/migrations.hpp"

namespace rotary::store {
namespace {

// An in-memory database that several connections of this process share through
// SQLite's memdb VFS. Unlike shared-cache mode it uses ordinary file locking, so a
// reader meeting the writer waits (busy timeout) instead of failing with "locked".
std::string memory_uri() {
  static std::atomic<unsigned> counter{0};
  return "file:/rotary-memory-" + std::to_string(counter.fetch_add(1)) + "?vfs=memdb";
}

}  // namespace

Store::Store(StoreOptions options) : options_(std::move(options)) {
  uri_ = options_.path == ":memory:" ? memory_uri() : options_.path;
  writer_ = open_connection(true);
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
    }
    writer_->reset_cached();  // no statement may hold the transaction open at COMMIT
    tx.commit();
  } catch (...) {
    // BEGIN, a savepoint or COMMIT failed: nothing of the batch is stored.
    for (std::size_t i = 0; i < batch.size(); ++i) {
      if (verdict[i] != Verdict::failed) batch[i]->failed(std::current_exception());
    }
    return;
  }
  for (std::size_t i = 0; i < batch.size(); ++i) {
    if (verdict[i] == Verdict::ran) batch[i]->committed();
  }
}

Store::ReaderLease::~ReaderLease() {
  conn_->reset_cached();
  std::lock_guard lock(store_.readers_mutex_);
  store_.idle_readers_.push_back(std::move(conn_));
}

Store::ReaderLease Store::lease_reader() {
  {
    std::lock_guard lock(readers_mutex_);
    if (stopping_.load()) throw StoreStopped();
    if (!idle_readers_.empty()) {
      auto conn = std::move(idle_readers_.back());
      idle_readers_.pop_back();
      return ReaderLease(*this, std::move(conn));
    }
  }
  return ReaderLease(*this, open_connection(false));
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
