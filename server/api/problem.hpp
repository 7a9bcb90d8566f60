#pragma once
// RFC 9457 problem details: every 4xx and 5xx answer is application/problem+json with
// type, title, status and detail, plus members that locate the problem (field, line,
// column) when known.
#include <boost/json/object.hpp>

#include <stdexcept>
#include <string>
#include <string_view>

#include "server/api/http_types.hpp"

namespace rotary::api {

class ApiError : public std::runtime_error {
 public:
  ApiError(int status, std::string slug, std::string title, const std::string& detail, boost::json::object extra = {});
  [[nodiscard]] int status() const { return status_; }
  [[nodiscard]] const std::string& slug() const { return slug_; }
  [[nodiscard]] const std::string& title() const { return title_; }
  [[nodiscard]] const boost::json::object& extra() const { return extra_; }
  ApiError& with_header(std::string name, std::string value);
  [[nodiscard]] const std::vector<Header>& headers() const { return headers_; }

 private:
  int status_;
  std::string slug_;
  std::string title_;
  boost::json::object extra_;
  std::vector<Header> headers_;
};

// The common cases, by status. A member of a JSON body that is wrong is a
// json::FieldError (422 naming it), a body that is not JSON a json::SyntaxError (400
// with line and column), a record that does not exist a store::NotFound (404): the
// router answers those, so that code below the API need not know HTTP.
ApiError bad_request(const std::string& detail, boost::json::object extra = {});    // 400
ApiError unauthorized(const std::string& detail);                                   // 401
ApiError forbidden(const std::string& detail);                                      // 403
ApiError not_found(const std::string& detail);                                      // 404
ApiError conflict(const std::string& detail, boost::json::object extra = {});       // 409
ApiError unsupported_media_type(std::string_view expected, std::string_view got);   // 415
ApiError unprocessable(const std::string& detail, boost::json::object extra = {});  // 422

Response problem_response(const ApiError& e);
Response problem_response(int status, std::string_view slug, std::string_view title, std::string_view detail);

}  // namespace rotary::api
