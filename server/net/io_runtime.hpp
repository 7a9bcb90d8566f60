#pragma once
// The daemon's one io_context and the threads that run it, plus signal handling.
// Asio stays out of this header so that only a few files compile it.
#include <functional>
#include <initializer_list>
#include <memory>

namespace boost::asio {
class io_context;
}

namespace rotary::net {

class IoRuntime {
 public:
  explicit IoRuntime(int threads);
  IoRuntime(const IoRuntime&) = delete;
  IoRuntime& operator=(const IoRuntime&) = delete;
  ~IoRuntime();

  // Calls fn(signal) (on an io thread) for each listed signal until stop().
  void on_signals(std::initializer_list<int> signals, std::function<void(int)> fn);
  // Runs the io_context on the calling thread and threads−1 more; returns after stop().
  void run();
  void stop();
  boost::asio::io_context& context();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rotary::net
