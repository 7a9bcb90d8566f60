#pragma once
// A small blocking HTTP/1.1 client over one keep-alive connection, for rotaryctl,
// the integration tests and the benchmarks. Beast stays inside the .cpp.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace rotary::client {

class ConnectionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct HttpResponse {
  int status = 0;
  std::vector<std::pair<std::string, std::string>> headers;  // names lower case
  std::string body;
  [[nodiscard]] std::optional<std::string> header(std::string_view lower_name) const;
};

struct Url {
  std::string host;
  std::uint16_t port = 80;
};
// "http://host:port" (a trailing path is not allowed); throws std::invalid_argument.
Url parse_url(std::string_view url);

class HttpClient {
 public:
  explicit HttpClient(const std::string& url, std::chrono::milliseconds timeout = std::chrono::seconds(60));
  HttpClient(const HttpClient&) = delete;
  HttpClient& operator=(const HttpClient&) = delete;
  HttpClient(HttpClient&&) noexcept;
  HttpClient& operator=(HttpClient&&) noexcept;
  ~HttpClient();

  void set_bearer_token(std::string token);
  // Reconnects once if the kept-alive connection was closed by the server.
  // Throws ConnectionError when the server cannot be reached.
  HttpResponse request(std::string_view method, std::string_view target, std::string_view body = {},
                       std::string_view content_type = {},
                       const std::vector<std::pair<std::string, std::string>>& extra_headers = {});
  HttpResponse get(std::string_view target) { return request("GET", target); }
  HttpResponse post_json(std::string_view target, std::string_view json) {
    return request("POST", target, json, "application/json");
  }

  // Reads a response body piece by piece as it arrives (server-sent events, big
  // exports); on_data returns false to stop. on_status, when given, hears the status
  // before the first piece. Uses a connection of its own.
  int stream(std::string_view target, const std::function<bool(std::string_view)>& on_data,
             const std::function<void(int)>& on_status = {});
  // The same for any method (a POST whose answer is a large body: a backup);
  // on_head hears the status and headers (an empty body) before the first piece.
  int stream(std::string_view method, std::string_view target, const std::function<bool(std::string_view)>& on_data,
             const std::function<void(const HttpResponse& head)>& on_head);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rotary::client
