#include "hopper/experiments/merge_request.hpp"

#include "hopper/common/errors.hpp"

namespace hopper {

const FieldTable<MergeRequest>& MergeRequest::fields() {
  using R = MergeRequest;
  using T = FieldType;
  // "files" without dashes: the CLI takes the shards as its positional arguments.
  static const FieldTable<R> table = {
      {"files", "files", T::texts, &R::files,
       "the shard CSVs (Python: a path or a list), their manifests (.json) beside them"},
      {"out", "--out", T::text, &R::out,
       "the merged CSV, none of the shards (its manifest is written beside it)"},
  };
  return table;
}

const CommandDoc& MergeRequest::doc() {
  static const CommandDoc d{
      "merge", "join the shard files of a sweep into the full result",
      "Joins the shard files of a sweep (`hopper sweep --shard K/N` with an output file, each\n"
      "CSV with its manifest beside it) into one CSV and its manifest: gaps, duplicate points\n"
      "and files of different sweeps are refused.\n",
      "a dict with the report's keys: csv, manifest, sweep (the sweep's fingerprint), files,\n"
      "points, rows.\n"};
  return d;
}

void MergeRequest::check() const {
  check_fields(*this, fields());
  if (files.empty()) throw InputError("files", "give at least one shard CSV");
  if (out.empty()) throw InputError("out", "give the merged CSV's path");
  for (const auto& f : files)
    if (f == out) throw InputError("out", "must not be one of the shard files");
  const SweepFiles f = SweepFiles::for_csv(out);
  check_regular_outputs({f.csv, f.manifest},
                        "a merged sweep is a CSV and a manifest, both regular files");
}

MergeReport run_merge(const MergeRequest& request) {
  request.check();
  MergeReport r;
  r.summary = merge_sweep_files(request.files, request.out);
  r.written = SweepFiles::for_csv(request.out);
  r.json = {{"csv", r.written.csv},           {"manifest", r.written.manifest},
            {"sweep", r.summary.fingerprint}, {"files", r.summary.files},
            {"points", r.summary.points},     {"rows", r.summary.rows}};
  return r;
}

}  // namespace hopper
