// The one CSV writer (RFC 4180) and the vocabulary of names and units it writes.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "hopper/common/csv.hpp"
#include "hopper/common/quantities.hpp"
#include "hopper/common/table.hpp"
#include "hopper/model/parameter_units.hpp"
#include "hopper/model/parameters.hpp"

using namespace hopper;

TEST(Csv, FieldsAreQuotedOnlyWhenRfc4180NeedsIt) {
  EXPECT_EQ(csv_field("hill-hill"), "hill-hill");
  EXPECT_EQ(csv_field("a,b.json"), "\"a,b.json\"");
  EXPECT_EQ(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_field("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(csv_field("cr\r"), "\"cr\r\"");
  EXPECT_EQ(csv_field(""), "");
}

TEST(Csv, SplitUndoesTheQuoting) {
  const std::vector<std::string> fields = {"1", "a,b.json", "say \"hi\"", "", "x"};
  std::string line;
  for (std::size_t i = 0; i < fields.size(); ++i) line += (i ? "," : "") + csv_field(fields[i]);
  EXPECT_EQ(csv_split(line), fields);
}

TEST(Csv, WriterPutsTheUnitsLineThenTheHeaderThenRecords) {
  std::ostringstream out;
  CsvWriter csv(out, {"rank", "controller", "value", "hops"});
  csv.integer(1).text("my,profile.json").number(1.0708224372435242).integer(12).end_row();
  csv.integer(2).text("a_S").missing().integer(0).end_row();
  EXPECT_EQ(out.str(),
            "# units: rank=-, controller=-, value=1, hops=-\n"
            "rank,controller,value,hops\n"
            "1,\"my,profile.json\",1.070822437,12\n"
            "2,a_S,,0\n");
  std::istringstream in(out.str());
  const std::vector<std::string> lines = csv_data_lines(in);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(csv_split(lines[1])[1], "my,profile.json");
}

TEST(Csv, ExplicitUnitsNaNAndDigits) {
  std::ostringstream out;
  CsvWriter csv(out, std::vector<CsvColumn>{{"onset_s", "s"}, {"y", ""}}, 4);
  csv.number(0.123456).number(std::nan("")).end_row();
  EXPECT_EQ(out.str(), "# units: onset_s=s, y=m\nonset_s,y\n0.1235,\n");
}

TEST(Csv, AWrongRowOrAnUnknownNameIsAProgrammingError) {
  std::ostringstream out;
  CsvWriter csv(out, std::vector<std::string>{"t", "y"});
  csv.number(0);
  EXPECT_THROW(csv.end_row(), std::logic_error);
  std::ostringstream other;
  EXPECT_THROW(CsvWriter(other, std::vector<std::string>{"t_s"}),
               std::logic_error);  // units belong in the units line
}

TEST(Csv, TableWritesThroughTheWriter) {
  const Table t{{"y", "next_apex"}, {{1.05, 1.0612345678901}}};
  EXPECT_EQ(t.to_csv(), "# units: y=m, next_apex=m\ny,next_apex\n1.05,1.061234568\n");
}

TEST(Vocabulary, ProfileParametersAndTableOneNames) {
  EXPECT_EQ(quantity_unit("node_11"), "1");
  EXPECT_EQ(quantity_unit("Fmax"), "N");
  EXPECT_EQ(quantity_unit("W_CE"), "J");
  EXPECT_EQ(quantity_unit("y_star"), "m");
  EXPECT_FALSE(quantity_unit("node_"));
  EXPECT_FALSE(quantity_unit("y_m"));
  // Every Table 1 parameter has its unit there, which axis labels show in brackets.
  for (const std::string& p : Parameters::names()) EXPECT_TRUE(quantity_unit(p)) << p;
  EXPECT_EQ(parameter_unit("Fmax"), "[N]");
  EXPECT_EQ(parameter_unit("g"), "[m/s^2]");
  EXPECT_EQ(parameter_unit("w"), "[1]");
  EXPECT_EQ(parameter_unit("y_max"), "");  // in the vocabulary, but not a parameter
}

// docs/output_formats.md lists the vocabulary: the same names with the same units, both ways.
TEST(Vocabulary, TheDocsTableIsTheVocabulary) {
  std::ifstream in(std::string(HOPPER_SOURCE_DIR) + "/docs/output_formats.md");
  ASSERT_TRUE(in.good());
  const std::regex row(R"(^\| `([^`]+)` \| ([^ |]+) \|$)");
  std::map<std::string, std::string> documented;
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (std::regex_match(line, m, row)) documented[m[1]] = m[2];
  }
  const std::vector<std::string> names = quantity_names();
  EXPECT_EQ(documented.size(), names.size());
  for (const std::string& n : names) {
    ASSERT_TRUE(documented.count(n)) << n << " is not in docs/output_formats.md";
    EXPECT_EQ(documented[n], *quantity_unit(n)) << n;
  }
}
