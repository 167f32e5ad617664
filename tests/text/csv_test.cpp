// The one CSV reader: header, rows, fields and their errors with line numbers; CRLF; a last line
// without a newline; comments; quotes; streaming.
#include "text/csv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

namespace vireo::text {
namespace {

TEST(CsvReader, ReadsHeaderAndRowsWithTheirLines) {
  const auto t = parse_csv("a,b,c\n1,2,3\n\n4, 5 ,6\n", "t.csv");
  ASSERT_TRUE(t) << t.error();
  EXPECT_EQ(t->columns.names, (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(t->columns.header_line, 1);
  ASSERT_EQ(t->rows.size(), 2u);
  EXPECT_EQ(t->rows[0].line, 2);
  EXPECT_EQ(t->rows[1].line, 4);  // the blank line is skipped but counted
  EXPECT_EQ(t->rows[1].fields, (std::vector<std::string>{"4", "5", "6"}));
}

TEST(CsvReader, ReadsCrlfAndALastLineWithoutNewline) {
  const auto t = parse_csv("x,y\r\n1,2\r\n3,4", "t.csv");
  ASSERT_TRUE(t) << t.error();
  EXPECT_EQ(t->columns.names, (std::vector<std::string>{"x", "y"}));
  ASSERT_EQ(t->rows.size(), 2u);
  EXPECT_EQ(t->rows[0].fields, (std::vector<std::string>{"1", "2"}));
  EXPECT_EQ(t->rows[1].fields, (std::vector<std::string>{"3", "4"}));
  EXPECT_EQ(t->rows[1].line, 3);
}

TEST(CsvReader, KeepsEmptyFields) {
  const auto t = parse_csv("a,b,c\n1,,\n", "t.csv");
  ASSERT_TRUE(t);
  EXPECT_EQ(t->rows[0].fields, (std::vector<std::string>{"1", "", ""}));
}

TEST(CsvReader, SkipsCommentLinesWhenAsked) {
  const auto t = parse_csv("#timestamp [ns],filename\n  # note\n10,a.png\n", "data.csv",
                           {.header = false, .comment = '#'});
  ASSERT_TRUE(t) << t.error();
  EXPECT_TRUE(t->columns.names.empty());
  ASSERT_EQ(t->rows.size(), 1u);
  EXPECT_EQ(t->rows[0].line, 3);
  // Without a comment character, '#' is data.
  const auto u = parse_csv("#a,b\n1,2\n", "t.csv");
  ASSERT_TRUE(u);
  EXPECT_EQ(u->columns.names[0], "#a");
}

TEST(CsvReader, ReadsQuotedFields) {
  const auto f = split_csv_line(R"("a,b", "say ""hi""" ,c)");
  ASSERT_TRUE(f) << f.error();
  EXPECT_EQ(*f, (std::vector<std::string>{"a,b", "say \"hi\"", "c"}));
  EXPECT_EQ(split_csv_line("\"open").error(), "unterminated quote");
  EXPECT_EQ(split_csv_line("\"a\"b").error(), "text after a closing quote");
  EXPECT_EQ(parse_csv("a\n\"x\n", "t.csv").error(), "t.csv:2: unterminated quote");
}

TEST(CsvReader, EmptyTextHasNoHeader) {
  EXPECT_EQ(parse_csv("", "t.csv").error(), "t.csv: empty");
  EXPECT_EQ(parse_csv("\n\r\n", "t.csv").error(), "t.csv: empty");
  const auto t = parse_csv("", "t.csv", {.header = false});
  ASSERT_TRUE(t);
  EXPECT_TRUE(t->rows.empty());
}

TEST(CsvColumns, RequireNamesTheMissingColumn) {
  const auto t = parse_csv("\na,b\n1,2\n", "stereo.csv");
  ASSERT_TRUE(t);
  EXPECT_EQ(*t->columns.require("b"), 1u);
  EXPECT_EQ(t->columns.require("z_m").error(), "stereo.csv:2: no column 'z_m'");
  EXPECT_FALSE(t->columns.find("z_m"));
}

TEST(CsvColumns, FieldErrorsNameFileLineColumnAndValue) {
  const auto t = parse_csv("t,z_m\n1,2\n2,abc\n3\n4,nan\n", "stereo.csv");
  ASSERT_TRUE(t);
  const CsvColumns& c = t->columns;
  EXPECT_EQ(*c.number(t->rows[0], 1), 2.0);
  EXPECT_EQ(c.number(t->rows[1], 1).error(), "stereo.csv:3: field 'z_m': 'abc' is not a number");
  EXPECT_EQ(c.number(t->rows[2], 1).error(), "stereo.csv:4: field 'z_m': missing");
  EXPECT_EQ(c.number(t->rows[3], 1).error(),
            "stereo.csv:5: field 'z_m': 'nan' is not a finite number");
  EXPECT_TRUE(std::isnan(*c.number(t->rows[3], 1, NanPolicy::allow_nan)));
  EXPECT_EQ(*c.integer(t->rows[2], 0, 0), 3);
  EXPECT_EQ(c.integer(t->rows[1], 1).error(), "stereo.csv:3: field 'z_m': 'abc' is not an integer");
  EXPECT_EQ(c.integer(t->rows[0], 0, 5).error(), "stereo.csv:2: field 't': '1' is less than 5");
  // Beyond the header's columns: the column's number.
  EXPECT_EQ(c.message(7, 4, "extra"), "stereo.csv:7: field 'column 5': extra");
  EXPECT_EQ(c.message(7, std::string::npos, "bad row"), "stereo.csv:7: bad row");
}

TEST(CsvReader, StreamsRowByRow) {
  std::istringstream in("u,v\n1,2\n3,4");
  CsvReader r(in, "stdin");
  ASSERT_FALSE(r.start());
  EXPECT_EQ(r.columns().names, (std::vector<std::string>{"u", "v"}));
  auto a = r.next();
  ASSERT_TRUE(a && *a);
  EXPECT_EQ((*a)->line, 2);
  auto b = r.next();
  ASSERT_TRUE(b && *b);
  EXPECT_EQ((*b)->fields[1], "4");
  auto end = r.next();
  ASSERT_TRUE(end);
  EXPECT_FALSE(*end);
}

}  // namespace
}  // namespace vireo::text
