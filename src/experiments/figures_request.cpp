#include "hopper/experiments/figures_request.hpp"

#include <filesystem>

#include "hopper/activation/profile_io.hpp"
#include "hopper/common/atomic_file.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/json_file.hpp"
#include "hopper/common/provenance.hpp"
#include "hopper/common/seeds.hpp"
#include "hopper/experiments/data_dirs.hpp"

namespace hopper {

const FieldTable<FiguresRequest>& FiguresRequest::fields() {
  using R = FiguresRequest;
  using T = FieldType;
  static const std::string activations_help =
      "folder of the baselines {asym,robust,paper}_<fl>-<fv>.json (" +
      data_lookup_help(DataKind::activations) + ")";
  static const std::string fronts_help =
      "folder of the fronts front_<fl>-<fv>.csv (fig. 11; `hopper baselines --fronts`; " +
      data_lookup_help(DataKind::fronts) + ")";
  static const FieldTable<R> table = {
      {"profiles", "--activation", T::texts, &R::profile_files,
       "draw figs. 5-10 for these profile files, each beside the a_S of its system, instead of "
       "the paper's controllers"},
      {"out_dir", "--out-dir", T::text, &R::out_dir,
       "folder for the figures and their data (the CLI's default: results/figures, or <first "
       "profile's name>_figures; Python's: nowhere, the tables are returned)"},
      {"activations_dir", "--activations-dir", T::text, &R::activations_dir,
       activations_help.c_str()},
      {"fronts_dir", "--fronts-dir", T::text, &R::fronts_dir, fronts_help.c_str()},
      {"seed", "--seed", T::integer, &R::seed, "seed of the LIM runs (figures 9 and 10)", "", 0,
       static_cast<double>(kMaxSeed)},
  };
  return table;
}

const CommandDoc& FiguresRequest::doc() {
  static const CommandDoc d{
      "figures",
      "render the analogues of the paper's figures 5-10 and fig. 11 (gnuplot, CSV data)",
      "The analogues of the paper's figures 5-11: for the twelve paper controllers (a_S\n"
      "designed, a_H from the baseline files; fig. 11 from the fronts), or with profiles for\n"
      "those files, each beside the a_S of its system (figs. 5-10). The CSV data behind every\n"
      "figure goes to <out_dir>/data/ with <out_dir>/manifest.json; the CLI draws them with\n"
      "gnuplot, Python returns them for matplotlib (hopper.plot).\n",
      "a dict: \"out_dir\" (None when nothing was written); \"manifest\" (what manifest.json\n"
      "records, or would); \"tables\": {relative path of the CSV: {column: NumPy array}};\n"
      "\"controllers\": [{system, controller (the data files' name), label, y_star [m]}];\n"
      "\"lim_projection_legend\" (fig. 9's \"index: label system\" lines). A missing baseline\n"
      "gives a UserWarning (the CLI's warning) and that controller is left out.\n",
      nullptr,
      "hopper figures --no-render"};
  return d;
}

std::string FiguresRequest::output_folder() const {
  if (!out_dir.empty()) return out_dir;
  if (profiles.empty()) return "results/figures";
  return std::filesystem::path(profiles.front().file).stem().string() + "_figures";
}

FiguresRun run_figures(const FiguresRequest& request) {
  check_fields(request, FiguresRequest::fields());
  FiguresRun run;
  FigureSetOptions opt;
  for (const auto& own : request.profiles)
    opt.own.emplace_back(std::filesystem::path(own.file).filename().string(),
                         with_field("profiles", [&] { return own.controller.resolve(); }));
  if (request.write_files) {
    run.out_dir = request.output_folder();
    with_field("out_dir", [&] {
      ensure_writable_folder(run.out_dir);
      ensure_writable_folder(run.out_dir + "/data");
    });
  }
  run.manifest = {{"seed", request.seed}};
  if (opt.own.empty()) {
    opt.activations_dir = find_data_dir(DataKind::activations, request.activations_dir);
    opt.fronts_dir = find_data_dir(DataKind::fronts, request.fronts_dir);
    run.manifest["parameters"] = Parameters{}.to_json();
    run.manifest["activations_dir"] = opt.activations_dir;
    run.manifest["fronts_dir"] = opt.fronts_dir;
  } else {
    nlohmann::json profiles = nlohmann::json::array();
    for (std::size_t k = 0; k < opt.own.size(); ++k)
      profiles.push_back({{"file", request.profiles[k].file},
                          {"data_name", "own" + std::to_string(k)},
                          {"system", to_json(opt.own[k].second.system)}});
    run.manifest["profiles"] = profiles;
  }
  opt.seed = request.seed;
  opt.progress = request.progress;
  opt.note = request.note;
  run.set = compute_figure_set(opt);
  nlohmann::json& written = run.manifest["data"] = nlohmann::json::array();
  for (const auto& [rel, table] : run.set.tables) {
    if (request.write_files) write_file_atomically(run.out_dir + "/" + rel, table.to_csv());
    written.push_back(rel);
  }
  if (request.write_files)
    write_file_atomically(run.out_dir + "/data/lim_projection_legend.txt",
                          run.set.lim_projection_legend);
  return run;
}

nlohmann::json figures_manifest(const FiguresRun& run, bool rendered,
                                const std::vector<std::string>& failed) {
  nlohmann::json manifest = {{"provenance", provenance({{"command", "hopper figures"}})},
                             {"rendered", rendered && failed.empty()}};
  if (!failed.empty()) manifest["failed"] = failed;
  manifest.update(run.manifest);
  return manifest;
}

nlohmann::json write_figures_manifest(const FiguresRun& run, bool rendered,
                                      const std::vector<std::string>& failed) {
  const nlohmann::json manifest = figures_manifest(run, rendered, failed);
  const std::string path = run.out_dir + "/manifest.json";
  if (!same_apart_from_provenance(path, manifest.dump(2) + "\n")) write_json_file(path, manifest);
  return manifest;
}

}  // namespace hopper
