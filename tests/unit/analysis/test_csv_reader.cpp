#include <gtest/gtest.h>

#include "analysis/text/csv_reader.hpp"

using rotary::analysis::CsvReader;
using rotary::analysis::CsvRecord;
using rotary::analysis::CsvSyntaxError;

namespace {

std::vector<CsvRecord> read_all(std::string_view text) {
  CsvReader r(text);
  std::vector<CsvRecord> out;
  CsvRecord rec;
  while (r.next(rec)) out.push_back(rec);
  return out;
}

}  // namespace

TEST(CsvReader, SkipsCommentsAndBlankLinesAndCountsLines) {
  const auto recs = read_all("# comment\n\na,b\n  # indented comment\n1, 2 \n");
  ASSERT_EQ(recs.size(), 2u);
  EXPECT_EQ(recs[0].line, 3);
  EXPECT_EQ(recs[0].fields, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(recs[1].line, 5);
  EXPECT_EQ(recs[1].fields, (std::vector<std::string>{"1", "2"}));
}

TEST(CsvReader, HandlesCrlfBomAndMissingFinalNewline) {
  const auto recs = read_all("\xEF\xBB\xBFx,y\r\n3,4");
  ASSERT_EQ(recs.size(), 2u);
  EXPECT_EQ(recs[0].fields[0], "x");
  EXPECT_EQ(recs[0].fields[1], "y");
  EXPECT_EQ(recs[1].fields[1], "4");
}

TEST(CsvReader, QuotedFieldsKeepCommasQuotesAndNewlines) {
  const auto recs = read_all("\"B,W\",\"say \"\"hi\"\"\",\"two\nlines\"\nnext,1,2\n");
  ASSERT_EQ(recs.size(), 2u);
  EXPECT_EQ(recs[0].fields, (std::vector<std::string>{"B,W", "say \"hi\"", "two\nlines"}));
  EXPECT_EQ(recs[1].line, 3);  // the quoted newline counts
}

TEST(CsvReader, EmptyFieldsArePreserved) {
  const auto recs = read_all("a,,c,\n");
  ASSERT_EQ(recs.size(), 1u);
  EXPECT_EQ(recs[0].fields, (std::vector<std::string>{"a", "", "c", ""}));
}

TEST(CsvReader, UnterminatedQuoteNamesItsLineAndColumn) {
  try {
    read_all("a,b\n1,\"open\n");
    FAIL() << "expected an error";
  } catch (const CsvSyntaxError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.column(), 2);
  }
}

TEST(CsvReader, QuoteInsideUnquotedFieldIsAnError) {
  try {
    read_all("a,b\n1,2\"3\n");
    FAIL() << "expected an error";
  } catch (const CsvSyntaxError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.column(), 2);
  }
}

TEST(CsvReader, TextAfterClosingQuoteIsAnError) { EXPECT_THROW(read_all("\"a\"b,c\n"), CsvSyntaxError); }
