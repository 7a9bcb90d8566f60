#pragma once
// A request's body as JSON: 415 unless it says application/json, then the document
// (json::SyntaxError, a 400 with line and column, if it is not JSON). Members are
// read with json::FieldReader, whose errors are 422 naming the member.
#include <boost/json/value.hpp>

#include <string_view>

#include "server/api/http_types.hpp"
#include "server/json/field_reader.hpp"

namespace rotary::api {

boost::json::value parse_json_body(const Request& req);

// Throws 415 unless the request's Content-Type (without parameters) is `expected`.
void require_content_type(const Request& req, std::string_view expected);

}  // namespace rotary::api
