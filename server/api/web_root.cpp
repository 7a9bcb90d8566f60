#include "server/api/web_root.hpp"

#include <array>
#include <fstream>
#include <sstream>
#include <system_error>

namespace rotary::api {
namespace {

std::optional<std::string> read_regular_file(const std::filesystem::path& p) {
  std::error_code ec;
  // symlink_status: a link, even to a file inside, is not served (it could point out).
  if (!std::filesystem::is_regular_file(std::filesystem::symlink_status(p, ec)) || ec) return std::nullopt;
  std::ifstream in(p, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string etag_of(const std::filesystem::path& p, std::size_t size) {
  std::error_code ec;
  const auto t = std::filesystem::last_write_time(p, ec);
  const auto ticks = ec ? 0 : static_cast<long long>(t.time_since_epoch().count());
  return "\"" + std::to_string(size) + "-" + std::to_string(ticks) + "\"";
}

}  // namespace

bool is_servable_name(std::string_view name) {
  if (name.empty() || name.size() > 200 || name.front() == '.') return false;
  for (const char c : name) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '-' || c == '_';
    if (!ok) return false;
  }
  return true;
}

std::string_view content_type_for(std::string_view name) {
  static constexpr std::array<std::pair<std::string_view, std::string_view>, 12> types = {{
      {".html", "text/html; charset=utf-8"},
      {".js", "text/javascript; charset=utf-8"},
      {".mjs", "text/javascript; charset=utf-8"},
      {".css", "text/css; charset=utf-8"},
      {".json", "application/json"},
      {".svg", "image/svg+xml"},
      {".png", "image/png"},
      {".ico", "image/x-icon"},
      {".woff2", "font/woff2"},
      {".txt", "text/plain; charset=utf-8"},
      {".webmanifest", "application/manifest+json"},
      {".map", "application/json"},
  }};
  for (const auto& [ext, type] : types) {
    if (name.size() > ext.size() && name.substr(name.size() - ext.size()) == ext) return type;
  }
  return "application/octet-stream";
}

bool WebRoot::built() const {
  std::error_code ec;
  return std::filesystem::is_regular_file(dir_ / "index.html", ec);
}

std::optional<WebFile> WebRoot::find(std::string_view folder, std::string_view name, bool accepts_gzip) const {
  if (!is_servable_name(name) || (folder != "" && folder != "assets")) return std::nullopt;
  const std::filesystem::path p = folder.empty() ? dir_ / std::string(name) : dir_ / "assets" / std::string(name);
  WebFile f;
  std::optional<std::string> body;
  if (accepts_gzip) {
    std::filesystem::path gz = p;
    gz += ".gz";
    body = read_regular_file(gz);
    f.gzip = body.has_value();
  }
  if (!body) body = read_regular_file(p);
  if (!body) return std::nullopt;
  f.body = std::move(*body);
  f.content_type = std::string(content_type_for(name));
  // Vite names what it builds under assets/ by content hash: a name is never reused.
  f.cache_control = folder == "assets" ? "public, max-age=31536000, immutable" : "no-cache";
  f.etag = etag_of(p, f.body.size());
  if (f.gzip) f.etag.insert(f.etag.size() - 1, "-gz");
  return f;
}

}  // namespace rotary::api
