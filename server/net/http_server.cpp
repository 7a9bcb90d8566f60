#include "server/net/http_server.hpp"

#include <boost/asio/io_context.hpp>

#include "server/net/http_session.hpp"
#include "server/net/listener.hpp"

namespace rotary::net {

struct HttpServer::Impl {
  std::shared_ptr<HttpContext> context;
  std::shared_ptr<Listener> listener;
};

HttpServer::HttpServer(IoRuntime& io, const api::Router& router, HttpServerOptions options, RequestObserver observer,
                       std::shared_ptr<spdlog::logger> log)
    : impl_(std::make_unique<Impl>()) {
  const ListenOptions listen = options.listen;
  impl_->context = std::make_shared<HttpContext>(router, std::move(options), std::move(observer), log);
  impl_->listener = std::make_shared<Listener>(
      io.context(), listen, "http",
      [context = impl_->context](boost::asio::ip::tcp::socket socket, std::string peer) {
        return make_http_session(std::move(socket), std::move(peer), context);
      },
      std::move(log));
}

HttpServer::~HttpServer() {
  impl_->context->handlers.stop();
  impl_->context->streams.stop();
  impl_->context->handlers.join();
  impl_->context->streams.join();
}

std::uint16_t HttpServer::start() { return impl_->listener->start(); }

void HttpServer::shutdown(std::chrono::milliseconds grace, std::function<void(bool)> done) {
  impl_->context->stopping = true;
  impl_->listener->shutdown(grace, std::move(done));
}

}  // namespace rotary::net
