// `hopper merge`: joins the shard files of a sweep (`hopper sweep --shard K/N`) into the
// full result, refusing gaps, duplicates and files of different sweeps.
#include <spdlog/spdlog.h>
#include <sys/stat.h>

#include <cstdio>

#include "cli_common.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/experiments/sweep_store.hpp"
#include "output_files.hpp"
#include "search_commands.hpp"

namespace hopper::cli {
namespace {

struct MergeArgs {
  std::vector<std::string> inputs;
  std::string out;
};

int run_merge(const MergeArgs& a) {
  for (const auto& in : a.inputs)
    if (in == a.out) throw InputError("--out must not be one of the shard files");
  const SweepFiles f = SweepFiles::for_csv(a.out);
  // A CSV and its manifest beside it, both regular files (a device has no "beside").
  for (const std::string& path : {f.csv, f.manifest}) {
    check_output_option("--out", path);
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
      throw InputError("--out: cannot write " + quote_input(path) +
                       ": a merged sweep is a CSV and a manifest, both regular files");
  }
  const MergeSummary s = merge_sweep_files(a.inputs, a.out);
  spdlog::info("merged {} file(s) of sweep {} into {}", s.files, s.fingerprint, a.out);
  if (global_flags().json) {
    print_json({{"csv", f.csv},
                {"manifest", f.manifest},
                {"sweep", s.fingerprint},
                {"files", s.files},
                {"points", s.points},
                {"rows", s.rows}});
  } else {
    std::printf("merged %zu shard file(s): %zu points, %zu rows -> %s\n", s.files, s.points, s.rows,
                f.csv.c_str());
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
