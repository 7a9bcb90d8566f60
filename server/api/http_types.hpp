#pragma once
// HTTP requests and responses as plain values, so that request handling is a function
// from one to the other with no socket (and no Beast) in sight.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rotary::api {

enum class Method { get, head, post, put, patch, delete_, options, other };
Method method_from_name(std::string_view name);
std::string_view method_name(Method m);

struct Header {
  std::string name;  // lower case
  std::string value;
};

struct Request {
  Method method = Method::get;
  std::string target;  // as received: path and query
  std::vector<Header> headers;
  std::string body;
  std::string request_id;
  bool body_expected = false;  // Content-Length or chunked framing was given

  [[nodiscard]] std::optional<std::string_view> header(std::string_view lower_name) const;
};

// A body too big to build in memory is produced in chunks: each call appends the next
// piece to `out` and returns false after the last one.
using BodyWriter = std::function<bool(std::string& out)>;

// A body that goes on as long as the client listens (server-sent events): the
// session takes what is ready, writes it, and waits for the waker.
class EventFeed {
 public:
  virtual ~EventFeed() = default;
  // Appends what is ready to `out`; false once the feed has ended.
  virtual bool next(std::string& out) = 0;
  // Called from any thread when next() has something, or the end, to give. Must not block.
  virtual void on_ready(std::function<void()> waker) = 0;
  virtual void close() = 0;
};

// Why a WebSocket's server end is told the connection is over.
enum class SocketClose { client_closed, vanished, server_stopping };

// A request upgraded to a WebSocket, at its server end: the session hands it every
// text message the client sends and writes, in order, what next() gives, waking on
// on_ready. Sans-IO: the network is the session's (server/net), the rest is here.
class SocketPeer {
 public:
  virtual ~SocketPeer() = default;
  // The handshake is done: the connection is open.
  virtual void on_open() = 0;
  // A message from the client (text, or binary taken as text); answers, if any, come
  // through next().
  virtual void on_message(std::string_view text) = 0;
  // Appends the messages ready to send; false once the peer has ended, after its
  // last messages: the session then closes the connection.
  virtual bool next(std::vector<std::string>& out) = 0;
  // Called from any thread when next() has something, or the end, to give. Must not block.
  virtual void on_ready(std::function<void()> waker) = 0;
  // The connection is over (or is being closed by the server): called once.
  virtual void on_close(SocketClose why) = 0;
};

struct Response {
  int status = 200;
  std::string content_type = "application/json";
  std::vector<Header> headers;
  std::string body;
  BodyWriter stream;                   // when set, the body is streamed (chunked) and `body` is unused
  std::shared_ptr<EventFeed> events;   // when set, an endless stream of events
  std::shared_ptr<SocketPeer> socket;  // when set, the request is upgraded to a WebSocket
  std::string route;                   // the route pattern that answered, for metrics ("" if none)

  Response& with_header(std::string name, std::string value) {
    headers.push_back({std::move(name), std::move(value)});
    return *this;
  }
};

}  // namespace rotary::api
