#pragma once
// The files of a sweep, all written from here (one place to switch writers):
//  - <out>.csv: tidy CSV, one row per (grid point, fixed point), rows in point order:
//      # units: ...   (csv.hpp)
//      point, <axis names>, fixed_point, y_star, stable, <measure columns>, status
//    (a point without fixed point has one row with empty measure cells);
//  - the manifest <out without .csv>.json: configuration, fingerprint, shard, the points in
//    this file, failures, provenance (version, commit, seed, parameters);
//  - the journal <out>.journal while the sweep runs: a header line, then one JSON line per
//    finished point, each written with one write() and fsync'ed, so a killed run loses at
//    most the line being written (an incomplete last line is ignored on --resume).
// `merge` joins shard files into the full sweep, refusing gaps, duplicates and files of
// different sweeps.
#include <cstddef>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hopper/experiments/scheduler.hpp"
#include "hopper/experiments/sweep.hpp"

namespace hopper {

struct SweepFiles {
  std::string csv, manifest, journal;
  /// From the CSV path: manifest = path without ".csv" + ".json", journal = path + ".journal".
  static SweepFiles for_csv(const std::string& csv_path);
};

/// The sweep CSV's columns, in order: point, the axes, fixed_point, y_star, stable, the
/// measure columns, status (Python's sweep lists them as "columns", in this order).
std::vector<std::string> sweep_csv_columns(const SweepOptions& o);

std::string sweep_csv_header(const SweepOptions& options);
/// The CSV rows of one point (each ending in '\n'), numbers with 15 significant digits.
std::string sweep_csv_rows(const SweepOptions& options, const SweepPoint& point);

/// The points a shard owns, ascending.
std::vector<std::size_t> shard_items(std::size_t total, const Shard& shard);

/// The journal of a running sweep (root process only).
class SweepJournal {
 public:
  /// Starts a new journal at `path`, or with `resume` reopens it and loads its finished
  /// points (with `resume` and no journal yet: starts a new one, resumed_nothing() says so).
  /// Throws InputError: a journal exists and neither `resume` nor `force` is set; the path is
  /// not a regular file; the journal belongs to another sweep (fingerprint) or shard; a record
  /// lies outside the grid, belongs to another shard or has the wrong number of values.
  SweepJournal(const std::string& path, const SweepOptions& options, const Shard& shard,
               bool resume, bool force = false);
  ~SweepJournal();
  SweepJournal(const SweepJournal&) = delete;
  SweepJournal& operator=(const SweepJournal&) = delete;

  /// Appends one finished point (one write, then fsync); throws InputError on I/O errors.
  void append(const SweepPoint& point);
  const std::map<std::size_t, SweepPoint>& finished() const { return finished_; }
  /// True when --resume found no journal and a new one was started.
  bool resumed_nothing() const { return resumed_nothing_; }
  /// True when this object wrote a new journal file (not reopened one).
  bool fresh() const { return fresh_; }
  /// Removes the journal file (after the outputs are written).
  void remove();

 private:
  std::string path_;
  int fd_ = -1;
  bool resumed_nothing_ = false, fresh_ = false;
  std::map<std::size_t, SweepPoint> finished_;
};

/// Writes the CSV and the manifest (atomically: temporary file + rename) for the points of
/// `shard` (all present in `points`); `extra` is merged into the manifest (scheduler, timing).
void write_sweep_outputs(const SweepFiles& files, const SweepOptions& options, const Shard& shard,
                         const std::map<std::size_t, SweepPoint>& points,
                         const nlohmann::json& extra = nlohmann::json::object());

/// Refuses output paths that cannot each take a regular file, before any work and creating
/// nothing: check_output_path, and anything already there that is not a regular file (a
/// device such as /dev/null has no "beside" for a manifest). InputError naming "out":
/// "cannot write '<path>': <why>".
void check_regular_outputs(const std::vector<std::string>& paths, const std::string& why);

struct MergeSummary {
  std::size_t points = 0, rows = 0, files = 0;
  std::string fingerprint;
};

/// Joins the shard CSVs (each with its manifest beside it) into `out_csv` and its manifest.
/// Throws InputError: a file or manifest missing or malformed, files of different sweeps,
/// a point missing or present in more than one file.
MergeSummary merge_sweep_files(const std::vector<std::string>& shard_csvs,
                               const std::string& out_csv);

}  // namespace hopper
