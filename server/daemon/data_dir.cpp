#include "server/daemon/data_dir.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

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

}  // namespace

DataDir::DataDir(const std::filesystem::path& root) : root_(root) {
  std::error_code ec;
  std::filesystem::create_directories(root_ / "log", ec);
  if (ec) throw DataDirError("cannot create data directory " + root_.string() + ": " + ec.message());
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
