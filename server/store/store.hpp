#pragma once
// The database as the daemon uses it: one writer thread owning the only write
// connection, which groups the jobs queued at one moment into a single commit (each
// job in its own savepoint, so one job's failure undoes only that job), and readers
// on connections of their own. Callers block a worker thread, never an io thread.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "server/store/maintenance.hpp"
#include "server/store/sqlite.hpp"

namespace rotary::store {

struct StoreOptions {
  // A file name, or ":memory:" for a private in-memory database (tests) that the
  // writer and all readers share.
  std::string path;
  std::chrono::milliseconds busy_timeout{5000};
  std::size_t max_batch = 256;  // jobs per commit
  // Reader connections kept open between reads: a burst of concurrent reads opens
  // more, and those beyond this are closed as they finish (each holds a page cache).
  std::size_t max_idle_readers = 8;
};

class StoreStopped : public std::runtime_error {
 public:
  StoreStopped() : std::runtime_error("the store is shutting down") {}
};

class Store {
 public:
  explicit Store(StoreOptions options);
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;
  ~Store();

  // Runs fn(connection) on the writer thread inside a transaction and returns its
  // result once the commit is durable; rethrows fn's exception (nothing of fn kept).
  template <class F>
  auto write(F&& fn) -> std::invoke_result_t<F&, Connection&>;

  // Runs fn(connection) on a reader connection of this thread's choosing.
  template <class F>
  auto read(F&& fn) -> std::invoke_result_t<F&, Connection&>;

  // A read-only connection of the caller's own, for a read that outlives one call
  // (an export streamed while the client takes it). Its snapshot holds back WAL
  // checkpoints while a statement is open, so keep it no longer than the read.
  [[nodiscard]] std::unique_ptr<Connection> open_reader() const;

  [[nodiscard]] int schema_version() const { return schema_version_; }
  [[nodiscard]] int schema_version_at_open() const { return schema_version_before_; }
  [[nodiscard]] const std::string& path() const { return options_.path; }
  // Bytes free for an unprivileged user on the database's file system; nullopt for
  // an in-memory database or when the file system does not say.
  [[nodiscard]] std::optional<std::uintmax_t> disk_free_bytes() const;
  // Checks the database (on a reader of its own) and keeps the result for health.
  CheckResult check(CheckKind kind);
  [[nodiscard]] std::optional<CheckResult> last_check() const;
  // A consistent copy of the database into `target` (a new file), runs going on.
  BackupResult backup(const std::filesystem::path& target) const;
  // Reader connections open now: kept idle, and in use by a read.
  struct ReaderCounts {
    std::size_t idle = 0;
    std::size_t leased = 0;
  };
  [[nodiscard]] ReaderCounts reader_counts();

  // Finishes the queued jobs, stops the writer and closes every connection.
  void stop();

 private:
  struct Job {
    Job() = default;
    Job(const Job&) = delete;
    Job& operator=(const Job&) = delete;
    virtual ~Job() = default;
    virtual void run(Connection& conn) = 0;  // inside the transaction
    virtual void committed() = 0;
    virtual void failed(std::exception_ptr e) = 0;
  };
  template <class R>
  struct TypedJob;

  // A reader connection and the commit generation its open read transaction (if
  // any) was started at. In WAL mode a reader keeps its transaction between uses
  // while nothing has been committed since: starting one costs two fcntl() calls on
  // the database file, which is most of the time of a small read.
  struct Reader {
    std::unique_ptr<Connection> conn;
    std::optional<std::uint64_t> snapshot_generation;
  };

  class ReaderLease {
   public:
    ReaderLease(Store& store, Reader reader);
    ReaderLease(const ReaderLease&) = delete;
    ReaderLease& operator=(const ReaderLease&) = delete;
    ~ReaderLease();
    Connection& operator*() { return *reader_.conn; }

   private:
    Store& store_;
    Reader reader_;
    int exceptions_at_start_;
  };

  void submit(std::unique_ptr<Job> job);
  void writer_loop();
  void end_snapshot(Reader& r) const;
  void release_idle_snapshots();
  void checkpoint_if_due();
  void run_batch(std::vector<std::unique_ptr<Job>>& batch);
  ReaderLease lease_reader();
  std::unique_ptr<Connection> open_connection(bool writer) const;

  StoreOptions options_;
  std::string uri_;
  std::unique_ptr<Connection> writer_;
  int schema_version_ = 0;
  int schema_version_before_ = 0;

  std::mutex queue_mutex_;
  std::condition_variable queue_cv_;
  std::deque<std::unique_ptr<Job>> queue_;
  std::atomic<bool> stopping_{false};
  std::thread writer_thread_;

  std::atomic<std::uint64_t> generation_{0};  // commits so far
  bool reuse_snapshots_ = false;              // only in WAL mode, where readers never block the writer
  int wal_pages_ = 0;                         // WAL size after the last commit (writer thread)
  std::atomic<bool> reuse_paused_{false};     // the log is long: readers keep no snapshot
  std::mutex readers_mutex_;
  std::vector<Reader> idle_readers_;
  std::atomic<std::size_t> leased_readers_{0};
  mutable std::mutex check_mutex_;
  std::optional<CheckResult> last_check_;
};

template <class R>
struct Store::TypedJob final : Job {
  template <class F>
  explicit TypedJob(F&& f) : fn(std::forward<F>(f)) {}
  void run(Connection& conn) override {
    if constexpr (std::is_void_v<R>) {
      fn(conn);
    } else {
      value.emplace(fn(conn));
    }
  }
  void committed() override {
    if constexpr (std::is_void_v<R>) {
      promise.set_value();
    } else {
      promise.set_value(std::move(*value));
    }
  }
  void failed(std::exception_ptr e) override { promise.set_exception(std::move(e)); }

  std::function<R(Connection&)> fn;
  std::conditional_t<std::is_void_v<R>, bool, std::optional<R>> value{};
  std::promise<R> promise;
};

template <class F>
auto Store::write(F&& fn) -> std::invoke_result_t<F&, Connection&> {
  using R = std::invoke_result_t<F&, Connection&>;
  auto job = std::make_unique<TypedJob<R>>(std::forward<F>(fn));
  auto future = job->promise.get_future();
  submit(std::move(job));
  return future.get();
}

template <class F>
auto Store::read(F&& fn) -> std::invoke_result_t<F&, Connection&> {
  ReaderLease lease = lease_reader();
  return fn(*lease);
}

}  // namespace rotary::store
