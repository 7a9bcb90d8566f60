#pragma once
// A small RFC 4180 reader for the interchange tables: comma separated, optional
// double quotes, LF or CRLF, a UTF-8 BOM tolerated, '#' lines and blank lines
// skipped. Reports positions as 1-based line and field numbers.
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace rotary::analysis {

class CsvSyntaxError : public std::runtime_error {
 public:
  CsvSyntaxError(int line, int column, const std::string& message);
  [[nodiscard]] int line() const { return line_; }
  [[nodiscard]] int column() const { return column_; }

 private:
  int line_;
  int column_;
};

struct CsvRecord {
  int line = 0;                     // line of the record's first character
  std::vector<std::string> fields;  // surrounding spaces trimmed from unquoted fields
};

class CsvReader {
 public:
  explicit CsvReader(std::string_view text);
  // Reads the next data record into `out`; false at the end of the text.
  bool next(CsvRecord& out);

 private:
  void skip_ignorable_lines();
  void read_quoted(std::string& field, int column);

  std::string_view text_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

}  // namespace rotary::analysis
