#include "hopper/common/table.hpp"

#include <sstream>

#include "hopper/common/csv.hpp"

namespace hopper {

std::string Table::to_csv() const {
  std::ostringstream os;
  CsvWriter csv(os, columns);
  for (const auto& r : rows) {
    for (double v : r) csv.number(v);
    csv.end_row();
  }
  return os.str();
}

}  // namespace hopper
