#pragma once
// The data directory: database, logs, the port file and the first-start tokens. One
// rotaryd per directory, enforced with an advisory lock that dies with the process.
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace rotary::daemon {

class DataDirError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class DataDir {
 public:
  // Creates the directory (and log/) if needed and locks it; throws DataDirError
  // naming the other rotaryd's pid if it is in use.
  explicit DataDir(const std::filesystem::path& root);
  DataDir(const DataDir&) = delete;
  DataDir& operator=(const DataDir&) = delete;
  ~DataDir();

  [[nodiscard]] const std::filesystem::path& root() const { return root_; }
  [[nodiscard]] std::filesystem::path database() const { return root_ / "rotary.db"; }
  // What other users of the machine can read that they should not: the directory,
  // the database, the token file.
  [[nodiscard]] std::vector<std::string> exposure_warnings() const;
  // A database that does not exist yet is created empty with mode 0600 (SQLite
  // would make it 0644; its -wal and -shm files take the database's mode).
  void create_private_database() const;
  [[nodiscard]] std::filesystem::path log_dir() const { return root_ / "log"; }
  [[nodiscard]] std::filesystem::path port_file() const { return root_ / "rotaryd.port"; }
  // Written before the HTTP port file: whoever sees that one finds this one too.
  [[nodiscard]] std::filesystem::path acquisition_port_file() const { return root_ / "rotaryd.acquisition-port"; }
  [[nodiscard]] std::filesystem::path tokens_file() const { return root_ / "tokens.json"; }

  void write_port(std::uint16_t port) const;
  void write_acquisition_port(std::uint16_t port) const;
  void remove_port() const;
  // Writes the file with mode 0600 (atomically: a reader never sees half of it).
  void write_private(const std::filesystem::path& file, const std::string& content) const;

 private:
  std::filesystem::path root_;
  int lock_fd_ = -1;
};

}  // namespace rotary::daemon
