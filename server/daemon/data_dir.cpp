#include "server/daemon/data_dir.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <optional>

namespace rotary::daemon {
namespace {

void write_file_atomically(const std::filesystem::path& file, const std::string& content, mode_t mode) {
  const std::filesystem::path tmp = file.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, mode);
  if (fd < 0) throw DataDirError("cannot write " + tmp.string() + ": " + std::strerror(errno));
  ::fchmod(fd, mode);  // the umask must not widen or narrow what we chose
  std::size_t off = 0;
  while (off < content.size()) {
    const ssize_t n = ::write(fd, content.data() + off, content.size() - off);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string err = std::strerror(errno);
      ::close(fd);
      throw DataDirError("cannot write " + tmp.string() + ": " + err);
    }
    off += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    throw DataDirError("cannot write " + tmp.string() + ": " + std::strerror(errno));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) throw DataDirError("cannot rename " + tmp.string() + " to " + file.string() + ": " + ec.message());
  // The rename is durable only once the directory is: the token file must survive
  // a power cut as surely as the token hashes committed after it.
  const int dir =
      ::open(file.parent_path().empty() ? "." : file.parent_path().c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

// Why the data directory cannot be used, said as what it is: missing and not
// creatable, not a directory, or there but not writable by this user.
void prepare_root(const std::filesystem::path& root) {
  std::error_code ec;
  const auto status = std::filesystem::status(root, ec);
  if (std::filesystem::exists(status)) {
    if (!std::filesystem::is_directory(status)) {
      throw DataDirError("data directory " + root.string() + " exists and is not a directory");
    }
    if (::access(root.c_str(), W_OK | X_OK) != 0) {
      throw DataDirError("data directory " + root.string() + " exists but is not writable by this user (uid " +
                         std::to_string(::getuid()) + "): " + std::strerror(errno) +
                         "; give it to this user or choose another --data-dir");
    }
  } else {
    std::filesystem::create_directories(root, ec);
    if (ec) throw DataDirError("cannot create data directory " + root.string() + ": " + ec.message());
    // A new data directory is its owner's alone: it holds the tokens and the data.
    std::filesystem::permissions(root, std::filesystem::perms::owner_all, ec);
  }
}

}  // namespace

DataDir::DataDir(const std::filesystem::path& root) : root_(root) {
  prepare_root(root_);
  std::error_code ec;
  std::filesystem::create_directories(root_ / "log", ec);
  if (ec) throw DataDirError("cannot create " + (root_ / "log").string() + ": " + ec.message());
  const auto lock_path = root_ / "rotaryd.lock";
  lock_fd_ = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) throw DataDirError("cannot open " + lock_path.string() + ": " + std::strerror(errno));
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    std::string pid;
    std::ifstream(lock_path) >> pid;
    ::close(lock_fd_);
    lock_fd_ = -1;
    throw DataDirError("data directory " + root_.string() + " is in use by another rotaryd" +
                       (pid.empty() ? std::string() : " (pid " + pid + ")") +
                       "; stop it first or give another --data-dir");
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(lock_fd_, 0) == 0) {
    [[maybe_unused]] const auto n = ::pwrite(lock_fd_, pid.data(), pid.size(), 0);
  }
}

DataDir::~DataDir() {
  if (lock_fd_ >= 0) ::close(lock_fd_);  // releases the lock
}

void DataDir::create_private_database() const {
  const int fd = ::open(database().c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd >= 0) ::close(fd);  // EEXIST: it is there already, as it is
}

std::vector<std::string> DataDir::exposure_warnings() const {
  std::vector<std::string> out;
  const auto mode_of = [](const std::filesystem::path& p) -> std::optional<mode_t> {
    struct stat st {};
    if (::stat(p.c_str(), &st) != 0) return std::nullopt;
    return st.st_mode;
  };
  if (const auto m = mode_of(root_); m && (*m & (S_IROTH | S_IXOTH))) {
    out.push_back("the data directory " + root_.string() + " can be read by other users (chmod o-rwx)");
  }
  if (const auto m = mode_of(database()); m && (*m & S_IROTH)) {
    out.push_back("the database " + database().string() + " can be read by other users (chmod 600)");
  }
  if (const auto m = mode_of(tokens_file()); m && (*m & (S_IRGRP | S_IROTH | S_IWGRP | S_IWOTH))) {
    out.push_back("the token file " + tokens_file().string() +
                  " can be read by other users (chmod 600, or delete it once the tokens are kept elsewhere)");
  }
  return out;
}

void DataDir::write_port(std::uint16_t port) const {
  write_file_atomically(port_file(), std::to_string(port) + "\n", 0644);
}

void DataDir::write_acquisition_port(std::uint16_t port) const {
  write_file_atomically(acquisition_port_file(), std::to_string(port) + "\n", 0644);
}

void DataDir::remove_port() const {
  std::error_code ec;
  std::filesystem::remove(port_file(), ec);
  std::filesystem::remove(acquisition_port_file(), ec);
}

void DataDir::write_private(const std::filesystem::path& file, const std::string& content) const {
  write_file_atomically(file, content, 0600);
}

}  // namespace rotary::daemon
