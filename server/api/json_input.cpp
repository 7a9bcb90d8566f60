#include "server/api/json_input.hpp"

#include <algorithm>
#include <cctype>
#include <string>

#include "server/api/problem.hpp"

namespace rotary::api {

void require_content_type(const Request& req, std::string_view expected) {
  const auto ct = req.header("content-type");
  std::string_view media = ct.value_or("");
  media = media.substr(0, media.find(';'));
  while (!media.empty() && media.back() == ' ') media.remove_suffix(1);
  std::string lower(media);
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  if (lower != expected) throw unsupported_media_type(expected, ct.value_or(""));
}

boost::json::value parse_json_body(const Request& req) {
  require_content_type(req, "application/json");
  return json::parse_json_text(req.body);
}

}  // namespace rotary::api
