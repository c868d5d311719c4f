#include "hopper/experiments/fronts.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "hopper/activation/profile_io.hpp"
#include "hopper/common/atomic_file.hpp"
#include "hopper/common/csv.hpp"
#include "hopper/common/errors.hpp"

namespace hopper {

std::string front_path(const std::string& dir, ForceLength fl, ForceVelocity fv) {
  return dir + "/front_" + to_string(fl) + "-" + to_string(fv) + ".csv";
}

std::string front_member_path(const std::string& dir, ForceLength fl, ForceVelocity fv,
                              std::size_t k) {
  return dir + "/front_" + to_string(fl) + "-" + to_string(fv) + "/member_" + std::to_string(k) +
         ".json";
}

ParetoOptions FrontSetOptions::default_front_options() {
  ParetoOptions o;
  o.search.objectives = parse_objectives("P_H,LIM2_verified,W_CE");
  // Every candidate costs a verified LIM2 screen: a smaller budget than the Pareto default keeps
  // the six fronts within ~20 minutes on two cores (the members are re-scored in full).
  o.population = 32;
  o.generations = 50;
  return o;
}

std::vector<FrontOutcome> compute_fronts(const FrontSetOptions& options) {
  options.pareto.validate();
  const std::set<std::string> wanted(options.systems.begin(), options.systems.end());
  std::vector<FrontOutcome> out;
  for (const PaperSystem& entry : paper_table2()) {
    const SystemSpec system{entry.fl, entry.fv, options.parameters};
    const HopperModel model = system.model();
    if (!wanted.empty() && !wanted.count(model.name())) continue;
    FrontOutcome f;
    f.name = model.name();
    ParetoOptions po = options.pareto;
    for (const Controller& c :
         known_controllers(system, options.activations_dir, baseline_kinds(), options.note)) {
      po.seed_profiles.push_back(c.activation);
      f.seeds.push_back(c.label);
    }
    if (options.progress) {
      const std::string name = f.name;
      po.progress = [&options, name](const GaProgress& p) { options.progress(name, p); };
    }
    f.result = pareto_search(model, po);
    if (!f.result.front.empty()) {
      f.csv_path = front_path(options.out_dir, entry.fl, entry.fv);
      f.json_path = f.csv_path.substr(0, f.csv_path.size() - 4) + ".json";
      AtomicFile csv(f.csv_path);
      csv.stream() << pareto_csv(f.result);
      csv.commit();
      // Row k of the CSV as a profile file (member_k.json), loadable by every command.
      // (members of an earlier, longer front must not survive beside the new ones).
      const std::string member_dir = f.csv_path.substr(0, f.csv_path.size() - 4);
      std::filesystem::remove_all(member_dir);
      std::filesystem::create_directories(member_dir);
      nlohmann::json front = nlohmann::json::array();
      for (std::size_t k = 0; k < f.result.front.size(); ++k) {
        const ParetoPoint& p = f.result.front[k];
        const std::string member = front_member_path(options.out_dir, entry.fl, entry.fv, k);
        save_profile(member, *p.activation, system,
                     {{"generator", "hopper baselines --fronts"},
                      {"seed", po.seed},
                      {"front", f.csv_path},
                      {"row", k}},
                     values_json(p.full.values));
        nlohmann::json row = values_json(p.full.values);
        row["seeded"] = p.seeded;
        row["parameters"] = p.x;
        row["profile"] = member;
        front.push_back(row);
        f.members.push_back(member);
      }
      write_json_file(f.json_path,
                      {{"provenance", provenance({{"generator", "hopper baselines --fronts"},
                                                  {"seed", po.seed}})},
                       {"system", to_json(system)},
                       {"options", po.to_json()},
                       {"seeded_with", f.seeds},
                       {"csv", f.csv_path},
                       {"evaluations", f.result.evaluations},
                       {"wall_time_s", f.result.wall_time_s},
                       {"front", front}});
    }
    const bool stopped = f.result.termination == Termination::interrupted;
    out.push_back(std::move(f));
    if (stopped) break;  // the rest too
  }
  return out;
}

Table read_front_columns(const std::string& path, const std::vector<std::string>& columns) {
  std::ifstream in(path);
  if (!in) throw InputError("cannot open front file '" + path + "'");
  const std::vector<std::string> lines = csv_data_lines(in);  // units line skipped
  if (lines.empty()) throw InputError("front file '" + path + "' is empty");
  const std::vector<std::string> names = csv_split(lines.front());
  std::vector<std::size_t> idx;
  for (const auto& c : columns) {
    const auto it = std::find(names.begin(), names.end(), c);
    if (it == names.end()) throw InputError("front file '" + path + "' has no column '" + c + "'");
    idx.push_back(static_cast<std::size_t>(it - names.begin()));
  }
  Table t{columns, {}};
  for (std::size_t r = 1; r < lines.size(); ++r) {
    const std::vector<std::string> cells = csv_split(lines[r]);
    std::vector<double> row;
    bool complete = true;
    for (std::size_t i : idx) {
      if (i >= cells.size() || cells[i].empty()) {
        complete = false;
        break;
      }
      row.push_back(std::stod(cells[i]));
    }
    if (complete) t.add(row);
  }
  return t;
}

}  // namespace hopper
