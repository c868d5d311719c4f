#include "hopper/experiments/merge_request.hpp"

#include "hopper/common/errors.hpp"

namespace hopper {

void MergeRequest::check() const {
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
