#pragma once
// What `hopper merge` and Python's hopper.merge ask for: the shard CSVs of one sweep
// (`hopper sweep --shard K/N`, each with its manifest beside it) joined into one CSV and its
// manifest. The request checks its own input (errors name "files" or "out"); the merge
// refuses gaps, duplicates and files of different sweeps (sweep_store.hpp).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hopper/experiments/sweep_store.hpp"

namespace hopper {

struct MergeRequest {
  std::vector<std::string> files;  ///< the shard CSVs (their manifests .json beside them)
  std::string out;                 ///< the merged CSV (its manifest is written beside it)

  /// At least one shard; `out` none of them, and writable as a CSV with its manifest beside
  /// it, both regular files. Throws InputError naming "files" or "out".
  void check() const;
};

struct MergeReport {
  MergeSummary summary;
  SweepFiles written;
  /// {csv, manifest, sweep (fingerprint), files, points, rows}: what `--json` prints.
  nlohmann::json json;
};

/// Checks the request, then merges. Throws InputError (bad request, or shards that do not
/// make one sweep).
MergeReport run_merge(const MergeRequest& request);

}  // namespace hopper
