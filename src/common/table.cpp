#include "hopper/common/table.hpp"

#include <sstream>

namespace hopper {

std::string Table::to_csv() const {
  std::ostringstream os;
  os.precision(10);
  for (std::size_t i = 0; i < columns.size(); ++i) os << (i ? "," : "") << columns[i];
  os << '\n';
  for (const auto& r : rows) {
    for (std::size_t i = 0; i < r.size(); ++i) os << (i ? "," : "") << r[i];
    os << '\n';
  }
  return os.str();
}

}  // namespace hopper
