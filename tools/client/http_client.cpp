#include "tools/client/http_client.hpp"

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http.hpp>

#include <charconv>

namespace rotary::client {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;

std::optional<std::string> HttpResponse::header(std::string_view lower_name) const {
  for (const auto& [k, v] : headers) {
    if (k == lower_name) return v;
  }
  return std::nullopt;
}

Url parse_url(std::string_view url) {
  constexpr std::string_view scheme = "http://";
  if (!url.starts_with(scheme))
    throw std::invalid_argument("URL must start with http:// (got '" + std::string(url) + "')");
  std::string_view rest = url.substr(scheme.size());
  while (rest.ends_with('/')) rest.remove_suffix(1);
  if (rest.find('/') != std::string_view::npos) {
    throw std::invalid_argument("URL must be http://host:port without a path (got '" + std::string(url) + "')");
  }
  Url u;
  const std::size_t colon = rest.rfind(':');
  if (colon == std::string_view::npos || rest.ends_with(']')) {
    u.host = std::string(rest);
    return u;
  }
  u.host = std::string(rest.substr(0, colon));
  if (u.host.size() >= 2 && u.host.front() == '[' && u.host.back() == ']') u.host = u.host.substr(1, u.host.size() - 2);
  const std::string_view port = rest.substr(colon + 1);
  unsigned p = 0;
  const auto res = std::from_chars(port.data(), port.data() + port.size(), p);
  if (res.ec != std::errc{} || res.ptr != port.data() + port.size() || p == 0 || p > 65535) {
    throw std::invalid_argument("bad port in URL '" + std::string(url) + "'");
  }
  u.port = static_cast<std::uint16_t>(p);
  return u;
}

struct HttpClient::Impl {
  Impl(Url u, std::chrono::milliseconds t) : url(std::move(u)), timeout(t), stream(io) {}

  void connect(beast::tcp_stream& s) {
    tcp::resolver resolver(io);
    boost::system::error_code ec;
    const auto results = resolver.resolve(url.host, std::to_string(url.port), ec);
    if (ec) throw ConnectionError("cannot resolve " + url.host + ": " + ec.message());
    s.expires_after(timeout);
    s.connect(results, ec);
    if (ec) {
      throw ConnectionError("cannot connect to http://" + url.host + ":" + std::to_string(url.port) + ": " +
                            ec.message());
    }
    s.socket().set_option(tcp::no_delay(true));
  }

  http::request<http::string_body> make_request(std::string_view method, std::string_view target, std::string_view body,
                                                std::string_view content_type,
                                                const std::vector<std::pair<std::string, std::string>>& extra) {
    http::request<http::string_body> req;
    req.method_string(method);
    req.target(target);
    req.version(11);
    req.set(http::field::host, url.host + ":" + std::to_string(url.port));
    req.set(http::field::user_agent, "rotary-client");
    if (!token.empty()) req.set(http::field::authorization, "Bearer " + token);
    if (!content_type.empty()) req.set(http::field::content_type, content_type);
    bool chunked = false;
    for (const auto& [k, v] : extra) {
      if (k == "transfer-encoding" && v == "chunked") {
        chunked = true;
      } else {
        req.set(k, v);
      }
    }
    req.body() = std::string(body);
    req.keep_alive(true);
    if (chunked) {
      req.chunked(true);
    } else if (!body.empty() || method == "POST" || method == "PUT" || method == "PATCH") {
      req.prepare_payload();
    }
    return req;
  }

  HttpResponse once(const http::request<http::string_body>& req) {
    if (!connected) {
      connect(stream);
      connected = true;
    }
    stream.expires_after(timeout);
    boost::system::error_code write_ec;
    http::write(stream, req, write_ec);
    // A server may answer before taking the whole body (413, 401) and close: the
    // write then fails, but its answer is waiting to be read.
    const bool early_answer = write_ec == asio::error::broken_pipe || write_ec == asio::error::connection_reset;
    if (write_ec && !early_answer) throw boost::system::system_error(write_ec, "write");
    http::response_parser<http::string_body> parser;
    parser.body_limit(std::uint64_t{1} << 32);
    http::read(stream, buffer, parser);
    auto& res = parser.get();
    HttpResponse out;
    out.status = static_cast<int>(res.result_int());
    for (const auto& f : res) {
      std::string name(f.name_string());
      for (auto& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      out.headers.emplace_back(std::move(name), std::string(f.value()));
    }
    out.body = std::move(res.body());
    if (!res.keep_alive()) close();
    return out;
  }

  void close() {
    boost::system::error_code ec;
    stream.socket().shutdown(tcp::socket::shutdown_both, ec);
    stream.close();
    connected = false;
    buffer.clear();
  }

  Url url;
  std::chrono::milliseconds timeout;
  asio::io_context io;
  beast::tcp_stream stream;
  beast::flat_buffer buffer;
  bool connected = false;
  std::string token;
};

HttpClient::HttpClient(const std::string& url, std::chrono::milliseconds timeout)
    : impl_(std::make_unique<Impl>(parse_url(url), timeout)) {}
HttpClient::HttpClient(HttpClient&&) noexcept = default;
HttpClient& HttpClient::operator=(HttpClient&&) noexcept = default;
HttpClient::~HttpClient() = default;

void HttpClient::set_bearer_token(std::string token) { impl_->token = std::move(token); }

HttpResponse HttpClient::request(std::string_view method, std::string_view target, std::string_view body,
                                 std::string_view content_type,
                                 const std::vector<std::pair<std::string, std::string>>& extra_headers) {
  const auto req = impl_->make_request(method, target, body, content_type, extra_headers);
  // Only a request that may be repeated is sent again on a fresh connection: a POST
  // whose answer was lost may have been carried out.
  const bool idempotent = method == "GET" || method == "HEAD" || method == "PUT" || method == "DELETE";
  const bool was_connected = impl_->connected && idempotent;
  try {
    return impl_->once(req);
  } catch (const ConnectionError&) {
    throw;
  } catch (const boost::system::system_error& e) {
    impl_->close();
    // A kept-alive connection the server has since closed: try once on a new one.
    if (was_connected) {
      try {
        return impl_->once(req);
      } catch (const boost::system::system_error& e2) {
        impl_->close();
        throw ConnectionError(std::string("HTTP exchange failed: ") + e2.what());
      }
    }
    throw ConnectionError(std::string("HTTP exchange failed: ") + e.what());
  }
}

int HttpClient::stream(std::string_view target, const std::function<bool(std::string_view)>& on_data,
                       const std::function<void(int)>& on_status) {
  return stream("GET", target, on_data, [&](const HttpResponse& head) {
    if (on_status) on_status(head.status);
  });
}

int HttpClient::stream(std::string_view method, std::string_view target,
                       const std::function<bool(std::string_view)>& on_data,
                       const std::function<void(const HttpResponse& head)>& on_head) {
  beast::tcp_stream s(impl_->io);
  impl_->connect(s);
  auto req = impl_->make_request(method, target, {}, {}, {{"accept", "text/event-stream"}});
  s.expires_never();
  http::write(s, req);
  beast::flat_buffer buf;
  http::response_parser<http::buffer_body> parser;
  parser.body_limit(boost::none);
  http::read_header(s, buf, parser);
  const int status = static_cast<int>(parser.get().result_int());
  if (on_head) {
    HttpResponse head;
    head.status = status;
    for (const auto& f : parser.get()) {
      std::string name(f.name_string());
      for (auto& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      head.headers.emplace_back(std::move(name), std::string(f.value()));
    }
    on_head(head);
  }
  std::vector<char> chunk(64 * 1024);
  while (!parser.is_done()) {
    parser.get().body().data = chunk.data();
    parser.get().body().size = chunk.size();
    boost::system::error_code ec;
    http::read_some(s, buf, parser, ec);  // what has arrived: events must not wait for a full buffer
    if (ec && ec != http::error::need_buffer) break;
    const std::size_t n = chunk.size() - parser.get().body().size;
    if (n > 0 && !on_data(std::string_view(chunk.data(), n))) break;
  }
  boost::system::error_code ec;
  s.socket().shutdown(tcp::socket::shutdown_both, ec);
  return status;
}

}  // namespace rotary::client
