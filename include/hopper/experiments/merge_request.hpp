#pragma once
// What `hopper merge` and Python's hopper.merge ask for, written once (MergeRequest::fields,
// the table both front ends build their options from): the shard CSVs of one sweep
// (`hopper sweep --shard K/N`, each with its manifest beside it) joined into one CSV and its
// manifest. The request checks its own input (errors name "files" or "out"); the merge
// refuses gaps, duplicates and files of different sweeps (sweep_store.hpp).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hopper/experiments/command_doc.hpp"
#include "hopper/experiments/request_fields.hpp"
#include "hopper/experiments/sweep_store.hpp"

namespace hopper {

struct MergeRequest {
  std::vector<std::string> files;  ///< the shard CSVs (their manifests .json beside them)
  std::string out;                 ///< the merged CSV (its manifest is written beside it)

  /// Every option of the command, once: the CLI's and Python's options are built from it.
  static const FieldTable<MergeRequest>& fields();
  static const CommandDoc& doc();  ///< what the command computes and returns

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
