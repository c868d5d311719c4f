// `hopper merge`: joins the shard files of a sweep (`hopper sweep --shard K/N`) into the
// full result, refusing gaps, duplicates and files of different sweeps.
#include <spdlog/spdlog.h>

#include <cstdio>

#include "cli_common.hpp"
#include "hopper/experiments/merge_request.hpp"
#include "search_commands.hpp"

namespace hopper::cli {
namespace {

struct MergeArgs {
  std::vector<std::string> inputs;
  std::string out;
};

int run_merge(const MergeArgs& a) {
  const MergeReport r = hopper::run_merge(MergeRequest{a.inputs, a.out});
  spdlog::info("merged {} file(s) of sweep {} into {}", r.summary.files, r.summary.fingerprint,
               a.out);
  if (global_flags().json) {
    print_json(r.json);
  } else {
    std::printf("merged %zu shard file(s): %zu points, %zu rows -> %s\n", r.summary.files,
                r.summary.points, r.summary.rows, r.written.csv.c_str());
  }
  return 0;
}

const CommandRegistrar register_merge(
    "merge", search_command_description("merge"), [](CLI::App& sub) -> Runner {
      auto a = std::make_shared<MergeArgs>();
      sub.add_option("files", a->inputs, "shard CSV files (their manifests .json beside them)")
          ->required();
      sub.add_option("--out", a->out, "merged CSV (its manifest is written beside it)")->required();
      return [a] { return run_merge(*a); };
    });

}  // namespace
}  // namespace hopper::cli
