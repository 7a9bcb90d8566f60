#include "server/api/problem.hpp"

#include "server/json/json_text.hpp"

namespace rotary::api {

ApiError::ApiError(int status, std::string slug, std::string title, const std::string& detail,
                   boost::json::object extra)
    : std::runtime_error(detail),
      status_(status),
      slug_(std::move(slug)),
      title_(std::move(title)),
      extra_(std::move(extra)) {}

ApiError& ApiError::with_header(std::string name, std::string value) {
  headers_.push_back({std::move(name), std::move(value)});
  return *this;
}

ApiError bad_request(const std::string& detail, boost::json::object extra) {
  return {400, "bad-request", "Bad request", detail, std::move(extra)};
}
ApiError unauthorized(const std::string& detail) {
  ApiError e(401, "unauthorized", "Unauthorized", detail);
  e.with_header("www-authenticate", "Bearer realm=\"rotary\"");
  return e;
}
ApiError forbidden(const std::string& detail) { return {403, "forbidden", "Forbidden", detail}; }
ApiError not_found(const std::string& detail) { return {404, "not-found", "Not found", detail}; }
ApiError conflict(const std::string& detail, boost::json::object extra) {
  return {409, "conflict", "Conflict", detail, std::move(extra)};
}
ApiError unsupported_media_type(std::string_view expected, std::string_view got) {
  return {415, "unsupported-media-type", "Unsupported media type",
          "expected Content-Type " + std::string(expected) +
              (got.empty() ? std::string(", got none") : ", got '" + std::string(got) + "'")};
}
ApiError unprocessable(const std::string& detail, boost::json::object extra) {
  return {422, "unprocessable", "Unprocessable input", detail, std::move(extra)};
}

Response problem_response(const ApiError& e) {
  boost::json::object body = e.extra();
  body["type"] = "urn:rotary:problem:" + e.slug();
  body["title"] = e.title();
  body["status"] = e.status();
  body["detail"] = e.what();
  Response r;
  r.status = e.status();
  r.content_type = "application/problem+json";
  r.body = json::to_json_text(body);
  r.headers = e.headers();
  return r;
}

Response problem_response(int status, std::string_view slug, std::string_view title, std::string_view detail) {
  return problem_response(ApiError(status, std::string(slug), std::string(title), std::string(detail)));
}

}  // namespace rotary::api
