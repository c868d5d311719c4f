#include "hopper/experiments/report_table.hpp"

#include <stdexcept>

#include "hopper/common/csv.hpp"

namespace hopper {

void write_report_table_csv(std::ostream& out, const ReportTable& table, int digits) {
  if (table.shape.size() != 1) throw std::logic_error("a CSV is written of a 1-D table only");
  std::vector<std::string> names;
  for (const auto& c : table.columns) names.push_back(c.name);
  CsvWriter csv(out, names, digits);
  for (std::size_t row = 0; row < table.shape[0]; ++row) {
    for (const auto& c : table.columns) {
      if (const auto* d = std::get_if<std::vector<double>>(&c.values))
        csv.number(d->at(row));
      else if (const auto* i = std::get_if<std::vector<long long>>(&c.values))
        csv.integer(i->at(row));
      else if (const auto* b = std::get_if<std::vector<bool>>(&c.values))
        csv.integer(b->at(row) ? 1 : 0);
      else
        csv.text(std::get<std::vector<std::string>>(c.values).at(row));
    }
    csv.end_row();
  }
}

}  // namespace hopper
