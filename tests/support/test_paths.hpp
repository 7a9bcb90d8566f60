#pragma once
// Where the tests find the repository's data.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace rotary::test {

inline std::filesystem::path source_dir() { return ROTARY_SOURCE_DIR; }
inline std::filesystem::path gtm_dir() { return source_dir() / "data" / "gtm-t2"; }

inline std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + p.string());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + p.string());
}

}  // namespace rotary::test
