#include "analysis/text/csv_reader.hpp"

namespace rotary::analysis {
namespace {

bool is_blank(char c) { return c == ' ' || c == '\t'; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && (is_blank(s.back()) || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

}  // namespace

CsvSyntaxError::CsvSyntaxError(int line, int column, const std::string& message)
    : std::runtime_error("line " + std::to_string(line) + ", column " + std::to_string(column) + ": " + message),
      line_(line),
      column_(column) {}

CsvReader::CsvReader(std::string_view text) : text_(text) {
  if (text_.starts_with("\xEF\xBB\xBF")) pos_ = 3;
}

void CsvReader::skip_ignorable_lines() {
  while (pos_ < text_.size()) {
    std::size_t eol = text_.find('\n', pos_);
    if (eol == std::string_view::npos) eol = text_.size();
    const std::string_view line = trim(text_.substr(pos_, eol - pos_));
    if (!line.empty() && line.front() != '#') return;
    pos_ = eol < text_.size() ? eol + 1 : eol;
    ++line_;
  }
}

void CsvReader::read_quoted(std::string& field, int column) {
  const int start_line = line_;
  ++pos_;  // opening quote
  for (;;) {
    if (pos_ >= text_.size()) throw CsvSyntaxError(start_line, column, "unterminated quoted field");
    const char c = text_[pos_++];
    if (c == '"') {
      if (pos_ < text_.size() && text_[pos_] == '"') {
        field.push_back('"');
        ++pos_;
        continue;
      }
      return;
    }
    if (c == '\n') ++line_;
    field.push_back(c);
  }
}

bool CsvReader::next(CsvRecord& out) {
  skip_ignorable_lines();
  if (pos_ >= text_.size()) return false;
  out.line = line_;
  std::size_t n = 0;
  for (;;) {
    const int column = static_cast<int>(n) + 1;
    if (out.fields.size() <= n) out.fields.emplace_back();
    std::string& field = out.fields[n++];
    field.clear();
    while (pos_ < text_.size() && is_blank(text_[pos_])) ++pos_;
    if (pos_ < text_.size() && text_[pos_] == '"') {
      read_quoted(field, column);
      while (pos_ < text_.size() && (is_blank(text_[pos_]) || text_[pos_] == '\r')) ++pos_;
      if (pos_ < text_.size() && text_[pos_] != ',' && text_[pos_] != '\n') {
        throw CsvSyntaxError(line_, column, "unexpected character after a closing quote");
      }
    } else {
      std::size_t end = pos_;
      while (end < text_.size() && text_[end] != ',' && text_[end] != '\n') ++end;
      const std::string_view raw = text_.substr(pos_, end - pos_);
      if (raw.find('"') != std::string_view::npos) {
        throw CsvSyntaxError(line_, column, "a quote inside an unquoted field");
      }
      field.assign(trim(raw));
      pos_ = end;
    }
    if (pos_ >= text_.size()) break;
    if (text_[pos_++] == '\n') {
      ++line_;
      break;
    }
  }
  out.fields.resize(n);
  return true;
}

}  // namespace rotary::analysis
