#include "hopper/common/csv.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "hopper/common/quantities.hpp"

namespace hopper {

std::string csv_field(std::string_view text) {
  if (text.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(text);
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string csv_number(double v, int digits) {
  if (std::isnan(v)) return "";
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

namespace {

std::vector<CsvColumn> named_columns(const std::vector<std::string>& names) {
  std::vector<CsvColumn> out;
  for (const auto& n : names) out.push_back({n, ""});
  return out;
}

}  // namespace

std::string csv_preamble(const std::vector<CsvColumn>& columns) {
  std::string units = "# units:", header;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    const CsvColumn& c = columns[i];
    std::string unit = c.unit;
    if (unit.empty()) {
      const auto known = quantity_unit(c.name);
      if (!known) throw std::logic_error("CSV column '" + c.name + "' is not in quantities.hpp");
      unit = *known;
    }
    units += (i ? ", " : " ") + c.name + "=" + unit;
    header += (i ? "," : "") + csv_field(c.name);
  }
  return units + "\n" + header + "\n";
}

std::string csv_preamble(const std::vector<std::string>& names) {
  return csv_preamble(named_columns(names));
}

CsvWriter::CsvWriter(std::ostream& out, std::vector<CsvColumn> columns, int digits)
    : out_(out), columns_(columns.size()), digits_(digits) {
  out_ << csv_preamble(columns);
}

CsvWriter::CsvWriter(std::ostream& out, const std::vector<std::string>& names, int digits)
    : CsvWriter(out, named_columns(names), digits) {}

void CsvWriter::separator() {
  if (fields_++) out_ << ',';
}

CsvWriter& CsvWriter::number(double v) {
  separator();
  out_ << csv_number(v, digits_);
  return *this;
}

CsvWriter& CsvWriter::integer(std::int64_t v) {
  separator();
  out_ << v;
  return *this;
}

CsvWriter& CsvWriter::text(std::string_view s) {
  separator();
  out_ << csv_field(s);
  return *this;
}

CsvWriter& CsvWriter::missing() {
  separator();
  return *this;
}

void CsvWriter::end_row() {
  if (fields_ != columns_) {
    throw std::logic_error("CSV row of " + std::to_string(fields_) + " fields, header of " +
                           std::to_string(columns_));
  }
  out_ << '\n';
  fields_ = 0;
}

std::vector<std::string> csv_data_lines(std::istream& in) {
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty() && line.front() == '#') continue;
    out.push_back(std::move(line));
  }
  return out;
}

std::vector<std::string> csv_split(std::string_view line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        out.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        out.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      out.emplace_back();
    } else {
      out.back() += c;
    }
  }
  return out;
}

}  // namespace hopper
