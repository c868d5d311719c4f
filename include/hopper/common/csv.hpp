#pragma once
// The one CSV writer of the tool (RFC 4180): every CSV it writes starts with a units line,
//   # units: t=s, y=m, force=N, a=1, phase=-
// then a header of quantity names (quantities.hpp: the JSON keys, no unit suffixes), then
// one record per row. A field holding a comma, a double quote, CR or LF is quoted, with its
// quotes doubled; numbers are written with a fixed number of significant digits and a
// missing value as an empty field. Readers: pandas `read_csv(f, comment="#")`, NumPy
// `genfromtxt(f, delimiter=",", names=True, skip_header=1)`, gnuplot as it is (a '#' line is
// a comment there); hopper's own readers skip '#' lines (csv_data_lines).
#include <cstdint>
#include <istream>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace hopper {

/// A column: its quantity name and unit ("" takes the unit from quantities.hpp).
struct CsvColumn {
  std::string name;
  std::string unit;
};

/// `text` as one RFC 4180 field (quoted only when it has to be).
std::string csv_field(std::string_view text);

/// The units line and the header of `columns` (each name's unit from the vocabulary unless
/// given; a name the vocabulary lacks and with no unit is a programming error: logic_error).
std::string csv_preamble(const std::vector<CsvColumn>& columns);
std::string csv_preamble(const std::vector<std::string>& names);

/// Writes records field by field; end_row() checks the row has one field per column.
class CsvWriter {
 public:
  CsvWriter(std::ostream& out, std::vector<CsvColumn> columns, int digits = 10);
  CsvWriter(std::ostream& out, const std::vector<std::string>& names, int digits = 10);

  CsvWriter& number(double v);  ///< NaN as an empty field
  CsvWriter& integer(std::int64_t v);
  CsvWriter& text(std::string_view s);
  CsvWriter& missing();  ///< an empty field
  void end_row();        ///< throws logic_error if the row's field count is wrong

  std::size_t columns() const { return columns_; }

 private:
  void separator();
  std::ostream& out_;
  std::size_t columns_ = 0, fields_ = 0;
  int digits_;
};

/// A number as CsvWriter writes it with `digits` significant digits ("" for NaN).
std::string csv_number(double v, int digits = 10);

/// The lines of a CSV stream that are not comments ('#' first): the header, then the records.
/// A record is one line (hopper's CSVs have no line breaks inside quoted fields).
std::vector<std::string> csv_data_lines(std::istream& in);

/// The fields of one CSV line (RFC 4180 quoting undone).
std::vector<std::string> csv_split(std::string_view line);

}  // namespace hopper
