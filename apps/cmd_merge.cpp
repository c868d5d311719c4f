// `hopper merge`: joins the shard files of a sweep (`hopper sweep --shard K/N`) into the
// full result, refusing gaps, duplicates and files of different sweeps.
#include <spdlog/spdlog.h>

#include <cstdio>

#include "cli_common.hpp"
#include "hopper/experiments/merge_request.hpp"
#include "request_options.hpp"

namespace hopper::cli {
namespace {

int run_merge_command(const RequestOptions<MergeRequest>& options) {
  const MergeRequest request = options.request();
  const MergeReport r = options.spelled([&] { return run_merge(request); });
  spdlog::info("merged {} file(s) of sweep {} into {}", r.summary.files, r.summary.fingerprint,
               request.out);
  if (global_flags().json) {
    print_json(r.json);
  } else {
    std::printf("merged %zu shard file(s): %zu points, %zu rows -> %s\n", r.summary.files,
                r.summary.points, r.summary.rows, r.written.csv.c_str());
  }
  return 0;
}

const CommandRegistrar register_merge(MergeRequest::doc(), [](CLI::App& sub) -> Runner {
  auto options = std::make_shared<RequestOptions<MergeRequest>>();
  options->add_to(sub, MergeRequest::fields());
  return [options] { return run_merge_command(*options); };
});

}  // namespace
}  // namespace hopper::cli
