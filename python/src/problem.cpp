// hopper.Problem: the search problem behind hopper.ga and hopper.pareto (the library's
// SearchProblem, built from the same SearchRequest) in pygmo's user-defined-problem shape —
// fitness(x), get_bounds(), get_nobj(), batch_fitness(dvs) — so that any Python optimiser
// can search activation profiles on the tool's own objectives, constraints and penalties.
#include <memory>

#include "bindings.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/parallel.hpp"
#include "hopper/experiments/search_request.hpp"
#include "request_binding.hpp"

namespace hopper::python {

using namespace pybind11::literals;

namespace {

class PyProblem {
 public:
  /// The problem of the keywords `kw` (SearchRequest::problem_fields, weights and
  /// screen_iterations also in their Python forms, as for hopper.ga).
  PyProblem(const py::object& system, py::kwargs kw) {
    if (system.is_none() || !py::isinstance<PySystem>(system))
      throw InputError("Problem needs a system (hopper.System)");
    system_ = system.cast<const PySystem&>().spec;
    if (kw.contains("weights")) kw["weights"] = weights_text(kw["weights"]);
    if (kw.contains("screen_iterations"))
      kw["screen_iterations"] = screen_text(kw["screen_iterations"]);
    SearchRequest r = request_from_kwargs(SearchRequest::problem_fields(), kw, "Problem");
    r.objective_named = kw.contains("objective");
    r.objectives_named = kw.contains("objectives") && !kw["objectives"].is_none();
    const SearchKind kind = r.kind();
    r.validate(kind);
    problem_ = r.problem(system_, kind == SearchKind::front);
    threads_ = r.threads;
  }

  /// The minimised objective vector of x, as the GA and the front minimise it.
  py::array_t<double> fitness(const py::handle& x) const {
    const std::vector<double> v = parameters(x);
    std::vector<double> f;
    {
      py::gil_scoped_release release;
      f = problem_->evaluate(v).minimised;
    }
    return to_array(f);
  }

  /// pygmo's batch shape: n parameter vectors, flat (n * dim) or as rows (n, dim); returns
  /// the fitness vectors in the same shape (flat n * nobj, or rows (n, nobj)), computed on
  /// `threads` threads with the GIL released (the values do not depend on the thread count).
  py::array_t<double> batch_fitness(const py::handle& dvs) const {
    const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(dvs);
    const std::size_t dim = problem_->family().dimension();
    if (!a || (a.ndim() != 1 && a.ndim() != 2) ||
        (a.ndim() == 2 && a.shape(1) != static_cast<py::ssize_t>(dim)) ||
        a.size() % static_cast<py::ssize_t>(dim) != 0)
      throw InputError("dvs must hold n parameter vectors of " + std::to_string(dim) +
                       " values: flat (n * dim) or rows (n, dim)");
    const std::size_t n = static_cast<std::size_t>(a.size()) / dim;
    std::vector<std::vector<double>> xs(n);
    for (std::size_t i = 0; i < n; ++i) {
      xs[i].assign(a.data() + i * dim, a.data() + (i + 1) * dim);
      for (double v : xs[i])
        if (!std::isfinite(v)) throw InputError("dvs must hold finite numbers");
    }
    const std::size_t nobj = problem_->objectives();
    std::vector<double> out(n * nobj);
    {
      py::gil_scoped_release release;
      parallel_for(n, threads_, [&](std::size_t i) {
        const std::vector<double> f = problem_->evaluate(xs[i]).minimised;
        std::copy(f.begin(), f.end(), out.begin() + static_cast<std::ptrdiff_t>(i * nobj));
      });
    }
    py::array_t<double> r = to_array(out);
    if (a.ndim() == 2) r = r.reshape({static_cast<py::ssize_t>(n), static_cast<py::ssize_t>(nobj)});
    return r;
  }

  /// Every measure the evaluation computed, the verdict and both objective forms.
  py::dict evaluate(const py::handle& x) const {
    const std::vector<double> v = parameters(x);
    Candidate c;
    {
      py::gil_scoped_release release;
      c = problem_->evaluate(v);
    }
    nlohmann::json values = nlohmann::json::object();
    for (const auto& [k, val] : c.values) values[k] = val;
    return py::dict("status"_a = to_string(c.status), "message"_a = c.message,
                    "feasible"_a = c.feasible, "violation"_a = c.violation,
                    "values"_a = to_python(values), "objectives"_a = to_array(c.objectives),
                    "minimised"_a = to_array(c.minimised), "x"_a = to_array(c.x));
  }

  /// The profile of x on the problem's system.
  PyProfile profile(const py::handle& x) const {
    PyProfile p;
    p.activation = problem_->family().make(parameters(x));
    p.activation_json = p.activation->to_json();
    p.system = system_;
    p.label = "hopper.Problem " + problem_->family().name();
    p.provenance_extra = {{"generator", "hopper.Problem.profile (Python)"}};
    return p;
  }

  py::tuple get_bounds() const {
    const auto [lo, hi] = problem_->family().bounds();
    return py::make_tuple(to_array(lo), to_array(hi));
  }
  std::size_t get_nobj() const { return problem_->objectives(); }
  std::string get_name() const { return "hopper " + problem_->family().name() + " profile"; }
  std::vector<std::string> parameter_names() const { return problem_->family().parameter_names(); }
  std::vector<std::string> objective_keys() const {
    std::vector<std::string> keys;
    for (const auto& o : problem_->spec().objectives) keys.push_back(o.key);
    return keys;
  }
  const SystemSpec& system() const { return system_; }

 private:
  std::vector<double> parameters(const py::handle& x) const {
    std::vector<double> v = to_vector(x, "x");
    if (v.size() != problem_->family().dimension())
      throw InputError("x must hold " + std::to_string(problem_->family().dimension()) +
                       " parameters (got " + std::to_string(v.size()) + ")");
    return v;
  }

  SystemSpec system_;
  std::shared_ptr<const SearchProblem> problem_;
  int threads_ = 0;
};

}  // namespace

void bind_problem(py::module_& m) {
  // The keywords are SearchRequest::problem_fields(): the signature line and the parameters
  // are written from it, as def_command writes a command's.
  const auto& table = SearchRequest::problem_fields();
  static const std::string init_doc =
      "__init__(self, system: object, *, " + keyword_parameters(table) +
      ") -> None\n\nThe problem of these keywords, as hopper.ga's and hopper.pareto's (objectives: "
      "several, as hopper.pareto's; threads: of batch_fitness).\n\nParameters\n  system : "
      "hopper.System\n" +
      keyword_docs(table);
  py::class_<PyProblem> problem(m, "Problem", R"doc(
The search problem behind hopper.ga and hopper.pareto, for an optimiser of your own: profiles
of one family on one system, judged on the same objectives, constraints and penalties, in
pygmo's user-defined-problem shape (pygmo.problem(hopper.Problem(...)) works as is).

fitness(x) is MINIMISED: a maximised measure appears negated (P_H -> -P_H), and every
infeasible x (no stable orbit, a violated constraint) gets values at or above 1e6, ranked by
how far it got, so any feasible x beats any infeasible one. LIM objectives are the search's
cheap screening estimates, as inside hopper.ga. The keywords: help(hopper.Problem.__init__).
)doc");
  {
    py::options manual_signature;
    manual_signature.disable_function_signatures();
    problem.def(py::init([](const py::object& system, const py::kwargs& kw) {
                  return PyProblem(system, kw);
                }),
                "system"_a, init_doc.c_str());
  }
  problem
      .def("fitness", &PyProblem::fitness, "x"_a,
           "fitness(x): the minimised objective vector of parameters x (an array of get_nobj() "
           "values; >= 1e6 for an infeasible x).")
      .def("batch_fitness", &PyProblem::batch_fitness, "dvs"_a,
           "batch_fitness(dvs): the fitness of n parameter vectors, flat (n * dim, pygmo's "
           "batch shape) or rows (n, dim); returned flat or as rows (n, nobj). Runs on the "
           "problem's threads with the GIL released; equal to fitness() one at a time.")
      .def("evaluate", &PyProblem::evaluate, "x"_a,
           "evaluate(x): {status, message, feasible, violation, values (every measure computed: "
           "y_max [m], period [s], W_CE [J], ...), objectives (natural values), minimised, x}.")
      .def("profile", &PyProblem::profile, "x"_a,
           "profile(x): the hopper.Profile of parameters x on the problem's system.")
      .def("get_bounds", &PyProblem::get_bounds,
           "get_bounds(): (lower, upper) arrays of the family's parameters.")
      .def("get_nobj", &PyProblem::get_nobj, "get_nobj(): the number of objectives.")
      .def("get_name", &PyProblem::get_name)
      .def_property_readonly("parameter_names", &PyProblem::parameter_names,
                             "names of the family's parameters, in the order of x")
      .def_property_readonly("objectives", &PyProblem::objective_keys,
                             "the objective keys, in the order of fitness(x)")
      .def_property_readonly(
          "system", [](const PyProblem& p) { return PySystem{p.system()}; }, "its hopper.System")
      // Immutable and stateless between calls: copies (pygmo deep-copies its problem) share it.
      .def("__copy__", [](const PyProblem& p) { return p; })
      .def(
          "__deepcopy__", [](const PyProblem& p, const py::dict&) { return p; }, "memo"_a);
  m.attr("Problem").attr("__module__") = "hopper";
}

}  // namespace hopper::python
