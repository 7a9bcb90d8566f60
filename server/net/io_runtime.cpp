#include "server/net/io_runtime.hpp"

#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>

#include <thread>
#include <vector>

namespace rotary::net {

struct IoRuntime::Impl {
  explicit Impl(int n) : threads(n < 1 ? 1 : n), io(threads), signals(io) {}
  int threads;
  boost::asio::io_context io;
  boost::asio::signal_set signals;
  std::function<void(int)> on_signal;

  void wait_signal() {
    signals.async_wait([this](const boost::system::error_code& ec, int sig) {
      if (ec) return;
      if (on_signal) on_signal(sig);
      wait_signal();
    });
  }
};

IoRuntime::IoRuntime(int threads) : impl_(std::make_unique<Impl>(threads)) {}
IoRuntime::~IoRuntime() = default;

void IoRuntime::on_signals(std::initializer_list<int> signals, std::function<void(int)> fn) {
  for (int s : signals) impl_->signals.add(s);
  impl_->on_signal = std::move(fn);
  impl_->wait_signal();
}

namespace {

// A completion handler that throws unwinds out of run(); the io_context itself is
// fine, so the thread goes back to running it (the pattern Asio documents).
void run_until_stopped(boost::asio::io_context& io) {
  for (;;) {
    try {
      io.run();
      return;
    } catch (...) {
      if (io.stopped()) return;
    }
  }
}

}  // namespace

void IoRuntime::run() {
  auto guard = boost::asio::make_work_guard(impl_->io);
  std::vector<std::thread> extra;
  for (int i = 1; i < impl_->threads; ++i) extra.emplace_back([this] { run_until_stopped(impl_->io); });
  run_until_stopped(impl_->io);
  for (auto& t : extra) t.join();
}

void IoRuntime::stop() {
  boost::system::error_code ignored;
  impl_->signals.cancel(ignored);
  impl_->io.stop();
}

boost::asio::io_context& IoRuntime::context() { return impl_->io; }

}  // namespace rotary::net
