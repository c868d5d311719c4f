#pragma once
// A tidy table of numbers: named columns (quantities.hpp names), one row per observation,
// written as CSV by the one writer (csv.hpp: units line, header, records).
#include <string>
#include <vector>

namespace hopper {

struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;

  void add(std::vector<double> row) { rows.push_back(std::move(row)); }
  bool empty() const { return rows.empty(); }
  /// CSV text: units line, header, one record per row (NaN as an empty field).
  std::string to_csv() const;
};

}  // namespace hopper
