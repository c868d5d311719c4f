#pragma once
// A tidy table: named columns (with units in the names), one row per
// observation, written as CSV.
#include <string>
#include <vector>

namespace hopper {

struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;

  void add(std::vector<double> row) { rows.push_back(std::move(row)); }
  bool empty() const { return rows.empty(); }
  /// CSV text with a header row.
  std::string to_csv() const;
};

}  // namespace hopper
