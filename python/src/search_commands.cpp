// hopper.ga and hopper.pareto: the searches of `hopper ga`, their keywords SearchRequest's
// table (experiments/search_request.hpp): one champion profile with its history, or a Pareto
// front with a profile per point.
#include "bindings.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/experiments/search_request.hpp"
#include "request_binding.hpp"

namespace hopper::python {

using namespace pybind11::literals;

namespace {

/// `start`: None, one start or a list of them. A start is a Profile or a profile file (any
/// kind) run on `system` as the CLI runs a --start file and labelled like it, or node values
/// (a parameter vector of the family; so a list of numbers is one start).
void add_starts(SearchSeeds& seeds, const py::object& start, const py::object& system) {
  if (start.is_none()) return;
  bool several = false;
  if (!is_profile_like(start) && py::isinstance<py::sequence>(start))
    for (const auto& item : start.cast<py::sequence>())
      several = several || is_profile_like(item) || py::hasattr(item, "__len__");
  for (const auto& item : several ? start.cast<py::list>() : py::list(py::make_tuple(start))) {
    if (!is_profile_like(item)) {
      seeds.parameters.push_back(to_vector(item, "start"));
      continue;
    }
    const auto profile = py::reinterpret_borrow<py::object>(item);
    seeds.profiles.push_back(
        controller_request(system, profile, std::nullopt).resolve().activation);
    seeds.labels.push_back(py::isinstance<PyProfile>(item) ? item.cast<const PyProfile&>().label
                                                           : path_string(item));
  }
}

/// The search (`run`: run_ga or run_front) of the keywords `kw`, the fields of `table` once
/// the Python-only forms (weights as a dict, screen_iterations as three integers, start as
/// Profiles or node values) are read as the CLI's, run as `hopper ga` runs it: every input
/// checked before a seed file is read, seeded with a_S and the system's baseline files (unless
/// seeds=False), the GIL released, progress as the one payload.
template <class Run>
Run search(const FieldTable<SearchRequest>& table, SearchKind kind, const py::object& system,
           const py::object& progress, py::kwargs kw,
           Run (*run)(const SearchRequest&, const SystemSpec&, const SearchHooks&)) {
  const std::string call = kind == SearchKind::front ? "pareto" : "ga";
  if (system.is_none() || !py::isinstance<PySystem>(system))
    throw InputError(call + " needs a system (hopper.System)");
  check_callable(progress, "progress");
  const py::object start = kw.attr("pop")("start", py::none());
  if (kw.contains("weights")) kw["weights"] = weights_text(kw["weights"]);
  if (kw.contains("screen_iterations"))
    kw["screen_iterations"] = screen_text(kw["screen_iterations"]);
  SearchRequest req = request_from_kwargs(table, kw, call.c_str());
  req.objectives_named = kw.contains("objectives") && !kw["objectives"].is_none();
  // Python's pareto() names the front's budget and algorithm without the CLI's "pareto_".
  if (kind == SearchKind::front)
    req.name = [](const std::string& key) { return key.rfind("pareto_", 0) ? key : key.substr(7); };
  add_starts(req.seeded, start, system);
  req.validate(kind);
  const SystemSpec& spec = system.cast<const PySystem&>().spec;
  req.add_known_seeds(spec);
  CallState state;
  SearchHooks hooks;
  hooks.interrupt.flag = state.flag();
  hooks.progress = python_callback<GaProgress>(
      progress, state, [call](const GaProgress& p) { return ga_progress_dict(p, call); });
  Run r;
  run_released(state, [&] { r = run(req, spec, hooks); });
  return r;
}

/// A profile the search found, on the system it searched.
PyProfile found(std::shared_ptr<const Activation> a, const SystemSpec& spec, std::string label,
                nlohmann::json provenance) {
  PyProfile p;
  p.activation = std::move(a);
  p.activation_json = p.activation->to_json();
  p.system = spec;
  p.label = std::move(label);
  p.provenance_extra = std::move(provenance);
  return p;
}

py::dict ga(const py::object& system, const py::object& progress, const py::kwargs& kw) {
  const GaRun run =
      search(SearchRequest::ga_fields(), SearchKind::ga, system, progress, kw, &run_ga);
  const SystemSpec& spec = system.cast<const PySystem&>().spec;
  if (!run.result.ok())
    throw ComputationError("ga " + spec.model().name() + ": " + run.result.message);
  py::dict d = result_dict(run.report), history;
  nlohmann::json provenance = {{"generator", "hopper.ga (Python)"}};
  provenance.update(run.provenance);
  PyProfile p = found(run.result.champion, spec, "ga " + spec.model().name(), provenance);
  p.start_height = run.result.analysis.measures.y_max;
  p.orbit = run.orbit;
  d["profile"] = py::cast(std::move(p));
  add_table_arrays(history, run.tables);
  d["history"] = history;
  return d;
}

py::dict pareto(const py::object& system, const py::object& progress, const py::kwargs& kw) {
  const FrontRun run =
      search(SearchRequest::pareto_fields(), SearchKind::front, system, progress, kw, &run_front);
  const SystemSpec& spec = system.cast<const PySystem&>().spec;
  py::dict d = result_dict(run.report), front;
  add_table_arrays(front, run.tables);  // the CSV's columns in its order, and nodes (k, dim)
  py::list profiles;
  for (std::size_t i = 0; i < run.result.front.size(); ++i) {
    const ParetoPoint& pt = run.result.front[i];
    PyProfile p =
        found(pt.activation, spec, "pareto " + spec.model().name() + " #" + std::to_string(i),
              {{"generator", "hopper.pareto (Python)"}, {"options", run.options.to_json()}});
    if (pt.full.status == FitnessStatus::ok) {
      p.start_height = pt.full.values.at("y_max");
      p.orbit = values_json(pt.full.values);
    }
    profiles.append(py::cast(std::move(p)));
  }
  d["front"] = front;
  d["profiles"] = profiles;
  return d;
}

const char* const kSearchParameters =
    "  system   : hopper.System\n"
    "  progress : None or a callable receiving {done, total, stage, elapsed, eta}\n"
    "             (docs/python.md, \"Progress\") with generation, generations, best_fitness,\n"
    "             evaluations, elapsed_s [s], evaluations_per_s, eta_s [s] after every step,\n"
    "             from a worker thread with the GIL held\n";

}  // namespace

void bind_search(py::module_& m) {
  const std::string head = "system: object, *, progress: object = None";
  def_command(m, SearchRequest::doc(), SearchRequest::ga_fields(), head, kSearchParameters, &ga,
              "system"_a, py::kw_only(), "progress"_a = py::none());
  def_command(m, SearchRequest::pareto_doc(), SearchRequest::pareto_fields(), head,
              kSearchParameters, &pareto, "system"_a, py::kw_only(), "progress"_a = py::none());
}

}  // namespace hopper::python
