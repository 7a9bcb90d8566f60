#pragma once
// The dashboard's built files (web/dist) as rotaryd serves them: one directory, two
// levels (the root and assets/), names without separators or leading dots, regular
// files only — so no request can name anything outside it.
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace rotary::api {

struct WebFile {
  std::string body;
  std::string content_type;
  std::string cache_control;
  std::string etag;
  bool gzip = false;  // body is the precompressed .gz sibling
};

class WebRoot {
 public:
  explicit WebRoot(std::filesystem::path dir) : dir_(std::move(dir)) {}
  [[nodiscard]] const std::filesystem::path& dir() const { return dir_; }
  [[nodiscard]] bool built() const;  // index.html is there
  // `folder` is "" or "assets"; nullopt when there is no such file to serve.
  [[nodiscard]] std::optional<WebFile> find(std::string_view folder, std::string_view name, bool accepts_gzip) const;

 private:
  std::filesystem::path dir_;
};

// "text/javascript; charset=utf-8" for "a.js", …; application/octet-stream otherwise.
std::string_view content_type_for(std::string_view name);
bool is_servable_name(std::string_view name);

}  // namespace rotary::api
