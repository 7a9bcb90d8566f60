#pragma once
// The real rotaryd as a child process on a temporary data directory and a free port.
#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace rotary::test {

class TempDir {
 public:
  explicit TempDir(const std::string& tag = "rotary");
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir();
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

class DaemonProcess {
 public:
  DaemonProcess(std::filesystem::path data_dir, std::vector<std::string> extra_args = {});
  DaemonProcess(const DaemonProcess&) = delete;
  DaemonProcess& operator=(const DaemonProcess&) = delete;
  ~DaemonProcess();  // SIGKILL if still running

  // Starts rotaryd and waits until it serves (its port file appears). Throws if it
  // exits first, with what it printed.
  void start(std::chrono::seconds timeout = std::chrono::seconds(20));
  // Starts rotaryd and waits for it to exit; returns the exit status.
  int run_to_exit(std::chrono::seconds timeout = std::chrono::seconds(20));

  [[nodiscard]] std::uint16_t port() const { return port_; }
  [[nodiscard]] std::uint16_t acquisition_port() const { return acquisition_port_; }
  [[nodiscard]] const std::filesystem::path& data_dir() const { return data_dir_; }
  [[nodiscard]] std::string url() const { return "http://127.0.0.1:" + std::to_string(port_); }
  [[nodiscard]] std::string token(const std::string& role) const;  // from tokens.json
  [[nodiscard]] std::string output() const;                        // stdout and stderr so far
  [[nodiscard]] pid_t pid() const { return pid_; }
  [[nodiscard]] bool running();

  void signal(int sig) const;
  // Waits for the process to exit; returns its exit status, or −signal if killed.
  int wait(std::chrono::seconds timeout = std::chrono::seconds(30));
  void kill_hard();  // SIGKILL and reap
  // Later starts listen on the ports of the last one (as a daemon with fixed ports
  // would), so that clients that keep an address reconnect to the restarted daemon.
  void keep_ports() { keep_ports_ = true; }

 private:
  void spawn();
  std::filesystem::path data_dir_;
  std::vector<std::string> extra_args_;
  std::filesystem::path output_file_;
  pid_t pid_ = -1;
  std::uint16_t port_ = 0;
  std::uint16_t acquisition_port_ = 0;
  int status_ = 0;
  bool keep_ports_ = false;
};

// Sends raw bytes on a new connection and returns what the server answers until it
// closes or `timeout` passes (for requests no well-behaved client would send).
// With stop_after_response false, reads on until the server closes.
// A blocking TCP socket connected to 127.0.0.1:port (the caller closes it); throws.
int connect_loopback(std::uint16_t port);

std::string raw_exchange(std::uint16_t port, const std::string& bytes,
                         std::chrono::milliseconds timeout = std::chrono::milliseconds(5000),
                         bool stop_after_response = true);
// The status code of the first response line of raw bytes ("HTTP/1.1 411 ..."), or 0.
int status_of(const std::string& raw_response);

}  // namespace rotary::test
