#pragma once
// The tables of a command's report, as data: named, typed columns of one shape (a grid's
// (ny, nx), an axis' (n)). A front end renders them without knowing the command — Python
// turns each column into one NumPy array of the table's shape (python/src/convert.cpp,
// table_arrays) — so a result's arrays are built in one place, not field by field.
#include <cstddef>
#include <ostream>
#include <string>
#include <variant>
#include <vector>

namespace hopper {

struct ReportColumn {
  using Values = std::variant<std::vector<double>, std::vector<long long>, std::vector<bool>,
                              std::vector<std::string>>;
  std::string name;  ///< the key of the column in a result ("y", "converged")
  std::string unit;  ///< "m", "s", "" for none
  Values values;     ///< row-major over the table's shape
};

struct ReportTable {
  std::vector<std::size_t> shape;  ///< the product is every column's size
  std::vector<ReportColumn> columns;
};

/// A one-dimensional table as CSV (csv.hpp: the units line from the vocabulary, then the
/// header and one record per row; NaN as an empty field, booleans as 1 / 0).
void write_report_table_csv(std::ostream& out, const ReportTable& table, int digits = 12);

}  // namespace hopper
