#include "hopper/experiments/sweep_store.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

#include "hopper/activation/profile_io.hpp"
#include "hopper/common/atomic_file.hpp"
#include "hopper/common/csv.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/json_file.hpp"
#include "hopper/common/message_text.hpp"

namespace hopper {

namespace {

std::string number(double v) { return csv_number(v, 15); }

}  // namespace

SweepFiles SweepFiles::for_csv(const std::string& csv_path) {
  SweepFiles f;
  f.csv = csv_path;
  const std::string ext = ".csv";
  const bool has_ext =
      csv_path.size() > ext.size() && csv_path.compare(csv_path.size() - 4, 4, ext) == 0;
  f.manifest = (has_ext ? csv_path.substr(0, csv_path.size() - 4) : csv_path) + ".json";
  f.journal = csv_path + ".journal";
  return f;
}

std::vector<std::string> sweep_csv_columns(const SweepOptions& o) {
  std::vector<std::string> names = {"point"};
  for (const auto& a : o.axes) names.push_back(a.name);
  for (const char* n : {"fixed_point", "y_star", "stable"}) names.emplace_back(n);
  for (const auto& c : o.measure_columns()) names.push_back(c);
  names.emplace_back("status");
  return names;
}

std::string sweep_csv_header(const SweepOptions& o) { return csv_preamble(sweep_csv_columns(o)); }

std::string sweep_csv_rows(const SweepOptions& o, const SweepPoint& p) {
  const auto columns = o.measure_columns();
  std::string out;
  for (const SweepRow& r : sweep_rows(p)) {
    out += std::to_string(r.point);
    for (double v : r.values) out += "," + number(v);
    if (r.fixed_point >= 0)
      out += "," + std::to_string(r.fixed_point) + "," + number(r.y_star) + "," +
             (r.stable ? "1" : "0");
    else
      out += ",,,";
    for (const auto& c : columns) {
      const auto it = r.columns.find(c);
      out += ",";
      if (it != r.columns.end()) out += number(it->second);
    }
    out += "," + csv_field(r.status) + "\n";
  }
  return out;
}

std::vector<std::size_t> shard_items(std::size_t total, const Shard& shard) {
  std::vector<std::size_t> items;
  for (std::size_t k = static_cast<std::size_t>(shard.index); k < total;
       k += static_cast<std::size_t>(shard.count))
    items.push_back(k);
  return items;
}

namespace {

/// Why a journal record cannot belong to this sweep and shard ("" if it can).
std::string record_problem(const SweepPoint& p, const SweepOptions& o, const Shard& shard) {
  if (p.index >= o.size())
    return "point " + std::to_string(p.index) + " is outside the sweep's " +
           std::to_string(o.size()) + " points";
  if (!shard.owns(p.index))
    return "point " + std::to_string(p.index) + " does not belong to shard " + shard.to_string();
  if (p.values.size() != o.axes.size())
    return "point " + std::to_string(p.index) + " has " + std::to_string(p.values.size()) +
           " parameter value(s), the grid has " + std::to_string(o.axes.size()) + " axis/axes";
  const std::vector<double> expected = o.values(p.index);
  for (std::size_t d = 0; d < expected.size(); ++d)
    if (!(std::abs(p.values[d] - expected[d]) <= 1e-12 * std::max(1.0, std::abs(expected[d]))))
      return "point " + std::to_string(p.index) + " records " + o.axes[d].name + " = " +
             short_number(p.values[d]) + ", the grid has " + short_number(expected[d]);
  for (const auto& f : p.fixed_points) {
    if (!std::isfinite(f.y)) return "point " + std::to_string(p.index) + ": a non-finite height";
    for (const auto& [key, v] : f.values)
      if (!std::isfinite(v))
        return "point " + std::to_string(p.index) + ": " + key + " is not finite";
  }
  return {};
}

}  // namespace

SweepJournal::SweepJournal(const std::string& path, const SweepOptions& options, const Shard& shard,
                           bool resume, bool force)
    : path_(path) {
  const std::string fingerprint = options.fingerprint();
  const nlohmann::json header = {
      {"journal", "hopper-sweep"}, {"sweep", fingerprint}, {"shard", shard.to_string()}};
  const std::string shown = quote_input(path);
  struct stat st {};
  const bool exists = ::lstat(path.c_str(), &st) == 0;
  // A FIFO or device would block open() or swallow the records.
  if (exists && !S_ISREG(st.st_mode))
    throw InputError("journal " + shown + " exists and is not a regular file");
  if (resume && !exists) resumed_nothing_ = true;
  if (resume && exists) {
    std::ifstream in(path);
    if (!in) throw InputError("cannot read journal " + shown);
    std::string line;
    if (!std::getline(in, line)) throw InputError("journal " + shown + " is empty");
    nlohmann::json h = nlohmann::json::parse(line, nullptr, false);
    if (h.is_discarded() || !h.is_object() || !h.contains("journal") || !h["journal"].is_string() ||
        h["journal"] != "hopper-sweep")
      throw InputError(shown + " is not a sweep journal");
    if (!h.contains("sweep") || !h.contains("shard") || h["sweep"] != fingerprint ||
        h["shard"] != shard.to_string())
      throw InputError("journal " + shown +
                       " belongs to a different sweep or shard (configuration changed)");
    std::size_t good_bytes = line.size() + 1;
    for (std::size_t number = 2; std::getline(in, line); ++number) {
      if (in.eof()) break;  // no newline: the line being written when the run was killed
      const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
      if (j.is_discarded()) break;
      SweepPoint p;
      try {
        p = sweep_point_from_json(j);
      } catch (const InputError& e) {
        throw InputError("journal " + shown + " line " + std::to_string(number) + ": " + e.what());
      }
      const std::string problem = record_problem(p, options, shard);
      if (!problem.empty())
        throw InputError("journal " + shown + " line " + std::to_string(number) + ": " + problem +
                         " (not a record of this sweep; remove the journal or use --force)");
      finished_[p.index] = std::move(p);
      good_bytes += line.size() + 1;
    }
    in.close();
    fd_ = ::open(path.c_str(), O_WRONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd_ < 0 || ::ftruncate(fd_, static_cast<off_t>(good_bytes)) != 0 ||
        ::lseek(fd_, 0, SEEK_END) < 0)
      throw InputError("cannot reopen journal " + shown);
    return;
  }
  if (exists && !resume && !force)
    throw InputError("journal " + shown +
                     " exists (a killed or still running sweep): add --resume to continue it, or "
                     "--force to start over");
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NONBLOCK | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError("cannot write journal " + shown + ": " + std::strerror(errno));
  fresh_ = true;
  const std::string text = header.dump() + "\n";
  if (::write(fd_, text.data(), text.size()) != static_cast<ssize_t>(text.size()) ||
      ::fsync(fd_) != 0) {
    const int err = errno;
    ::close(fd_);
    fd_ = -1;
    std::remove(path.c_str());
    throw InputError("writing journal " + shown + " failed: " + std::strerror(err));
  }
}

SweepJournal::~SweepJournal() {
  if (fd_ >= 0) ::close(fd_);
}

void SweepJournal::append(const SweepPoint& p) {
  const std::string text = to_json(p).dump() + "\n";
  if (::write(fd_, text.data(), text.size()) != static_cast<ssize_t>(text.size()) ||
      ::fsync(fd_) != 0)
    throw InputError("writing journal '" + path_ + "' failed");
  finished_[p.index] = p;
}

void SweepJournal::remove() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  std::remove(path_.c_str());
}

void write_sweep_outputs(const SweepFiles& files, const SweepOptions& o, const Shard& shard,
                         const std::map<std::size_t, SweepPoint>& points,
                         const nlohmann::json& extra) {
  std::string csv = sweep_csv_header(o);
  nlohmann::json failures = nlohmann::json::array();
  std::vector<std::size_t> indices;
  std::size_t rows = 0;
  for (const auto& [k, p] : points) {
    if (!shard.owns(k)) continue;
    const std::string r = sweep_csv_rows(o, p);
    csv += r;
    rows += static_cast<std::size_t>(std::count(r.begin(), r.end(), '\n'));
    indices.push_back(k);
    if (p.status != "ok" || !p.message.empty())
      failures.push_back({{"point", k}, {"status", p.status}, {"message", p.message}});
  }
  nlohmann::json m = {
      {"format", "hopper-sweep-manifest"},
      {"format_version", 1},
      {"sweep", o.fingerprint()},
      {"configuration", o.to_json()},
      {"csv", files.csv},
      {"shard", shard.to_string()},
      {"points_total", o.size()},
      {"points_in_file", indices.size()},
      {"rows", rows},
      {"points", indices},
      {"failures", failures},
      {"provenance", provenance({{"generator", "hopper sweep"}, {"seed", o.seed}})}};
  if (extra.is_object()) m.update(extra);
  write_file_atomically(files.csv, csv);
  write_file_atomically(files.manifest, m.dump(2) + "\n");
}

void check_regular_outputs(const std::vector<std::string>& paths, const std::string& why) {
  for (const std::string& path : paths) {
    with_field("out", [&] { check_output_path(path); });
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
      throw InputError("out", "cannot write " + quote_input(path) + ": " + why);
  }
}

MergeSummary merge_sweep_files(const std::vector<std::string>& shard_csvs,
                               const std::string& out_csv) {
  if (shard_csvs.empty()) throw InputError("no shard files to merge");
  MergeSummary s;
  nlohmann::json configuration;
  std::string header, header_preamble;
  std::size_t total = 0;
  std::map<std::size_t, std::string> rows_of;  // point -> its CSV rows
  std::map<std::size_t, std::string> file_of;
  nlohmann::json failures = nlohmann::json::array(), sources = nlohmann::json::array();
  for (const auto& path : shard_csvs) {
    const SweepFiles f = SweepFiles::for_csv(path);
    const nlohmann::json m = read_json_file(f.manifest, "sweep manifest");
    const std::string shown = quote_input(f.manifest);
    if (!m.is_object() || m.value("format", nlohmann::json()) != "hopper-sweep-manifest" ||
        !m.contains("points") || !m.contains("sweep") || !m.contains("points_total"))
      throw InputError(shown + " is not a sweep manifest");
    auto field_error = [&](const char* field, const char* type) {
      return InputError(shown + ": field '" + field + "' must be " + type);
    };
    if (!m["sweep"].is_string()) throw field_error("sweep", "a string");
    if (!m["points_total"].is_number_unsigned() ||
        m["points_total"].get<std::uint64_t>() > 1000000000)
      throw field_error("points_total", "an integer in [0, 1e9]");
    if (!m["points"].is_array()) throw field_error("points", "an array of point indices");
    for (const auto& k : m["points"])
      if (!k.is_number_unsigned()) throw field_error("points", "an array of point indices");
    if (!m.contains("rows") || !m["rows"].is_number_unsigned())
      throw field_error("rows", "an integer");
    if (m.contains("failures") && !m["failures"].is_array())
      throw field_error("failures", "an array");
    if (m.contains("shard") && !m["shard"].is_string()) throw field_error("shard", "a string");
    if (m.contains("configuration") && !m["configuration"].is_object())
      throw field_error("configuration", "an object");
    const std::string fp = m["sweep"].get<std::string>();
    if (s.fingerprint.empty()) {
      s.fingerprint = fp;
      configuration = m.value("configuration", nlohmann::json::object());
      total = m["points_total"].get<std::size_t>();
    } else if (fp != s.fingerprint) {
      throw InputError("'" + path + "' belongs to a different sweep (fingerprint " + fp +
                       ", expected " + s.fingerprint + ")");
    }
    std::ifstream in(path);
    if (!in) throw InputError("cannot open shard file '" + path + "'");
    // The units line(s) and the header (csv.hpp) must be those of the first shard.
    std::string line, h, preamble;
    while (std::getline(in, h) && !h.empty() && h.front() == '#') preamble += h + "\n";
    if (header.empty()) {
      header = h;
      header_preamble = preamble;
    }
    if (h != header || preamble != header_preamble)
      throw InputError("'" + path + "' has a different CSV header");
    const auto fields = std::count(header.begin(), header.end(), ',');
    std::set<std::size_t> listed;
    for (const auto& k : m["points"]) listed.insert(k.get<std::size_t>());
    std::set<std::size_t> seen;
    std::size_t file_rows = 0, line_number = 1;
    while (std::getline(in, line)) {
      ++line_number;
      if (line.empty()) continue;
      if (std::count(line.begin(), line.end(), ',') != fields)
        throw InputError("'" + path + "' line " + std::to_string(line_number) + " has " +
                         std::to_string(std::count(line.begin(), line.end(), ',') + 1) +
                         " fields, the header " + std::to_string(fields + 1) + " (torn file?)");
      std::size_t k = 0;
      try {
        k = std::stoull(line.substr(0, line.find(',')));
      } catch (const std::exception&) {
        throw InputError("'" + path + "': malformed row '" + line.substr(0, 40) + "'");
      }
      if (!listed.count(k))
        throw InputError("'" + path + "': point " + std::to_string(k) +
                         " is not listed in its manifest");
      if (!seen.count(k)) {
        if (file_of.count(k))
          throw InputError("point " + std::to_string(k) + " is in both '" + file_of[k] + "' and '" +
                           path + "'");
        file_of[k] = path;
        seen.insert(k);
      }
      rows_of[k] += line + "\n";
      ++file_rows;
    }
    if (seen != listed)
      throw InputError("'" + path + "' lacks rows of points its manifest lists (truncated?)");
    if (file_rows != m["rows"].get<std::size_t>())
      throw InputError("'" + path + "' has " + std::to_string(file_rows) + " rows, its manifest " +
                       std::to_string(m["rows"].get<std::size_t>()) +
                       " (truncated, or not the CSV of that manifest?)");
    s.rows += file_rows;
    for (const auto& fl : m.value("failures", nlohmann::json::array())) failures.push_back(fl);
    sources.push_back({{"csv", path}, {"shard", m.value("shard", "")}});
    ++s.files;
  }
  for (std::size_t k = 0; k < total; ++k)
    if (!rows_of.count(k))
      throw InputError("point " + std::to_string(k) + " of " + std::to_string(total) +
                       " is missing (no shard file has it)");
  if (rows_of.size() != total)
    throw InputError("the shard files hold points beyond the sweep's " + std::to_string(total));
  std::string csv = header_preamble + header + "\n";
  std::vector<std::size_t> indices;
  for (const auto& [k, r] : rows_of) {
    csv += r;
    indices.push_back(k);
  }
  s.points = total;
  const SweepFiles out = SweepFiles::for_csv(out_csv);
  nlohmann::json m = {
      {"format", "hopper-sweep-manifest"},
      {"format_version", 1},
      {"sweep", s.fingerprint},
      {"configuration", configuration},
      {"csv", out.csv},
      {"shard", "0/1"},
      {"points_total", total},
      {"points_in_file", total},
      {"rows", s.rows},
      {"points", indices},
      {"failures", failures},
      {"merged_from", sources},
      {"provenance", provenance({{"generator", "hopper merge"},
                                 {"seed", configuration.contains("seed") &&
                                                  configuration["seed"].is_number_unsigned()
                                              ? configuration["seed"].get<unsigned>()
                                              : 0u}})}};
  write_file_atomically(out.csv, csv);
  write_file_atomically(out.manifest, m.dump(2) + "\n");
  return s;
}

}  // namespace hopper
