// `hopper continue`: pseudo-arclength continuation of the periodic orbits (fixed points of
// the apex map) of a FIXED feed-forward signal in one parameter; folds and period doublings
// located; branch CSV, JSON and the figure bifurcation_<name>.png.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <sstream>

#include "cli_common.hpp"
#include "distribution.hpp"
#include "gnuplot_render.hpp"
#include "hopper/common/atomic_file.hpp"
#include "hopper/common/csv.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "hopper/experiments/continuation_request.hpp"
#include "hopper/experiments/feedback_continuation_request.hpp"
#include "output_files.hpp"
#include "progress.hpp"
#include "request_options.hpp"
#include "stop_signals.hpp"

namespace hopper::cli {
namespace {

struct ContinueArgs {
  SystemOptions system;
  ControllerOptions controller;
  RequestOptions<ContinuationRequest> continuation;
  std::string out, figures;  // the CLI's files (Python returns the table instead)
  bool no_render = false;
};

std::string number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  return buf;
}

/// A CSV text with its header line turned into a gnuplot comment, for the figure's data
/// files (the units line already is one).
std::string with_commented_header(std::string csv) {
  csv.insert(csv.find('\n') + 1, "# ");
  return csv;
}

/// Branch points as tidy CSV (for --out) or as gnuplot blocks (header commented): one block
/// per run of equal stability, each run ending on the first point of the next. y_star: the
/// branch's fixed point.
std::string branch_table(const ContinuationResult& r, const std::vector<int>& lims, bool blocks) {
  std::vector<std::string> names = {"branch",  "point",  r.parameter, "y_star",
                                    "floquet", "period", "stable"};
  for (int d : lims) names.push_back("LIM" + std::to_string(d));
  std::ostringstream s;
  CsvWriter csv(s, names, 15);
  for (std::size_t b = 0; b < r.branches.size(); ++b) {
    const auto& pts = r.branches[b].points;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      auto row = [&](const BranchPoint& p, std::size_t idx, bool stable) {
        csv.integer(static_cast<std::int64_t>(b)).integer(static_cast<std::int64_t>(idx));
        csv.number(p.parameter).number(p.y).number(p.floquet).number(p.period);
        csv.integer(stable ? 1 : 0);
        for (int d : lims) {
          const auto it = p.lim.find("LIM" + std::to_string(d));
          it != p.lim.end() ? csv.number(it->second) : csv.missing();
        }
        csv.end_row();
      };
      row(pts[i], i, pts[i].stable);
      if (blocks && i + 1 < pts.size() && pts[i + 1].stable != pts[i].stable) {
        row(pts[i + 1], i + 1, pts[i].stable);
        s << "\n\n";
      }
    }
    if (blocks) s << "\n\n";
  }
  return blocks ? with_commented_header(s.str()) : s.str();
}

void write_figure(const std::string& dir, const std::string& name, const ContinuationResult& r,
                  const std::string& title, bool render) {
  ensure_writable_folder(dir);
  write_text_file(dir + "/" + name + "_branches.csv", branch_table(r, {}, true));
  std::ostringstream pts;
  CsvWriter csv(pts, {"type", r.parameter, "y_star", "floquet"}, 15);
  for (const auto& b : r.bifurcations)
    csv.text(b.type).number(b.parameter).number(b.y).number(b.floquet).end_row();
  write_text_file(dir + "/" + name + "_points.csv", with_commented_header(pts.str()));
  const std::string data = "'" + name + "_branches.csv'", marks = "'" + name + "_points.csv'";
  std::ostringstream b;
  b << "set multiplot layout 2,1 title '" << title << "' noenhanced\nset grid\n"
    << "set xlabel '" << r.parameter << " " << r.unit << "' noenhanced\nset ylabel 'y* [m]'\n"
    << "plot " << data
    << " using 3:($7==1?$4:1/0) with lines lw 2 lc rgb '#1f77b4' title 'stable', " << data
    << " using 3:($7==0?$4:1/0) with lines lw 2 dt 2 lc rgb '#d62728' title 'unstable', " << marks
    << " using 2:(strcol(1) eq 'fold'?$3:1/0) with points pt 7 ps 1.5 lc rgb 'black' title 'fold', "
    << marks
    << " using 2:(strcol(1) eq 'period_doubling'?$3:1/0) with points pt 5 ps 1.5 lc rgb '#2ca02c' "
       "title 'period doubling'\n"
    << "set ylabel 'floquet multiplier {/Symbol m}'\nset key bottom right\n"
    << "plot " << data
    << " using 3:($7==1?$5:1/0) with lines lw 2 lc rgb '#1f77b4' title 'stable', " << data
    << " using 3:($7==0?$5:1/0) with lines lw 2 dt 2 lc rgb '#d62728' title 'unstable', "
    << "1 with lines lc rgb 'gray' dt 3 notitle, -1 with lines lc rgb 'gray' dt 3 notitle, "
    << marks << " using 2:(strcol(1) eq 'fold'?$4:1/0) with points pt 7 ps 1.5 lc rgb 'black' "
    << "title 'fold ("
    << "{/Symbol m} = 1)', " << marks
    << " using 2:(strcol(1) eq 'period_doubling'?$4:1/0) with points pt 5 ps 1.5 "
       "lc rgb '#2ca02c' title 'period doubling ({/Symbol m} = -1)'\n";
  render_figure(dir, name, b.str(), 1000, 900, render);
}

/// A controller file (feedback_continuation_request.hpp): its one branch in (y, a), folds,
/// period doublings and Neimark-Sacker points.
int run_feedback_continue(const ContinueArgs& a) {
  if (!a.figures.empty())
    throw InputError("figures",
                     "the bifurcation figure is drawn for a feed-forward signal only "
                     "so far (write the branch with --out)");
  const FeedbackSetup setup = load_controller_file(
      a.controller.activation_file, a.system.overrides(), a.system.base(), a.controller.y0);
  ContinuationRequest request = a.continuation.request();
  request.interrupt = interrupt_flag();
  Progress progress("continuation", !global_flags().quiet);
  request.progress = [&progress](const std::string& stage, long done, long total) {
    progress.update(static_cast<std::size_t>(done), static_cast<std::size_t>(total), stage);
  };
  const FeedbackContinuationOptions o = feedback_continuation_options(request, setup);
  spdlog::info("continuing the orbit of {} in {} over [{}, {}]", setup.label, o.parameter,
               number(o.from), number(o.to));
  const FeedbackContinuationReport report = run_feedback_continuation(setup, o);
  const FeedbackContinuationResult& r = report.result;
  throw_if_interrupted(r);
  if (!r.ok()) throw ComputationError(setup.label + ": " + r.message);
  spdlog::info("{}", r.brief());
  if (!a.out.empty()) {
    std::ostringstream csv;
    write_report_table_csv(csv, report.tables().front().second, 15);
    write_text_file(a.out, csv.str());
    spdlog::info("branch points written to {}", a.out);
  }
  if (global_flags().json) {
    nlohmann::json j = report.to_json();
    if (!a.out.empty()) j["out"] = a.out;
    print_json(j);
    return 0;
  }
  std::printf("%s (%s), %s in [%s, %s] (base %s), section (%s)\n", setup.label.c_str(),
              to_string(setup.controller.kind).c_str(), o.parameter.c_str(), number(o.from).c_str(),
              number(o.to).c_str(), number(r.base_value).c_str(), r.dimension > 1 ? "y, a" : "y");
  std::printf("  branch: %zu points, ends: %s / %s\n", r.points.size(), r.start_end.c_str(),
              r.finish_end.c_str());
  for (const auto& b : r.bifurcations) {
    std::printf("  %-15s %s = %.8g  y* = %.6f m  multipliers", b.type.c_str(), o.parameter.c_str(),
                b.parameter, b.y);
    for (const auto& m : b.multipliers) std::printf(" %.5f%+.5fi", m.real(), m.imag());
    std::printf("\n");
  }
  if (r.bifurcations.empty())
    std::printf("  no fold, period doubling or Neimark-Sacker point in the range\n");
  return 0;
}

int run_continue(const ContinueArgs& a) {
  // Outputs first, creating nothing: a run of minutes must not fail at its end.
  check_output_option("--out", a.out);
  check_output_folder("--figures", a.figures);
  if (!a.controller.activation_file.empty() && is_controller_file(a.controller.activation_file))
    return run_feedback_continue(a);
  // The continuation never redesigns: --redesign is not an option of this command.
  const Controller c = resolve_controller(a.system, a.controller);
  ContinuationRequest request = a.continuation.request();
  request.interrupt = interrupt_flag();
  // Branch points as they are accepted (how many there will be is not known), then the LIMs.
  Progress progress("continuation", !global_flags().quiet);
  request.progress = [&progress](const std::string& stage, long done, long total) {
    progress.update(static_cast<std::size_t>(done), static_cast<std::size_t>(total), stage);
  };
  const ContinuationOptions o = continuation_options(request, c);
  const std::string& vary = request.vary;

  spdlog::info("continuing the orbits of {} in {} over [{}, {}] (base {})", c.label, vary,
               number(o.from), number(o.to), number(c.system.parameters.get(vary)));
  const ContinuationReport report = run_continuation(c, o);
  const ContinuationResult& r = report.result;
  throw_if_interrupted(r);
  if (!r.ok()) throw ComputationError(c.label + ": " + r.message);
  spdlog::info("{}", r.brief());

  if (!a.out.empty()) {
    write_text_file(a.out, branch_table(r, o.lim, false));
    spdlog::info("branch points written to {}", a.out);
  }
  const std::string name =
      "bifurcation_" + to_string(c.system.fl) + "-" + to_string(c.system.fv) + "_" + vary;
  if (!a.figures.empty()) {
    write_figure(a.figures, name, r, c.label + ": orbits of the frozen signal against " + vary,
                 !a.no_render && gnuplot_available());
    spdlog::info("figure {}/{}.png", a.figures, name);
  }
  if (global_flags().json) {
    nlohmann::json j = report.to_json();
    if (!a.out.empty()) j["out"] = a.out;
    if (!a.figures.empty()) j["figure"] = a.figures + "/" + name + ".png";
    print_json(j);
    return 0;
  }
  std::printf("%s, frozen signal, %s in [%s, %s] (base %s)\n", c.label.c_str(), vary.c_str(),
              number(o.from).c_str(), number(o.to).c_str(), number(report.base_value).c_str());
  for (std::size_t i = 0; i < r.branches.size(); ++i) {
    const auto& b = r.branches[i];
    std::printf("  branch %zu: %zu points, ends: %s / %s\n", i, b.points.size(),
                b.start_end.c_str(), b.finish_end.c_str());
  }
  for (const auto& b : r.bifurcations)
    std::printf("  %-15s %s = %.8g  y* = %.6f m  floquet = %+.6f\n", b.type.c_str(), vary.c_str(),
                b.parameter, b.y, b.floquet);
  if (r.bifurcations.empty()) std::printf("  no fold or period doubling in the range\n");
  return 0;
}

const CommandRegistrar register_continue(ContinuationRequest::doc(), [](CLI::App& sub) -> Runner {
  auto a = std::make_shared<ContinueArgs>();
  a->system.add_to(sub);
  // The signal is frozen: --redesign is not an option of this command.
  sub.add_option("--activation", a->controller.activation_file,
                 "the frozen signal: a saved profile (JSON) or CSV t_s,a (default: a_S "
                 "designed at the base parameters), or a feedback controller file (--vary: "
                 "one of its parameters u0 G_F G_L G_V l_ref delay u_flight tau_act tau_deact, "
                 "or a Table 1 one)");
  sub.add_option("--y0", a->controller.y0,
                 "a_S: fix the design apex height; a profile: start of the orbit search [m]");
  a->continuation.add_to(sub, ContinuationRequest::fields());
  sub.add_option("--out", a->out, "CSV of the branch points");
  sub.add_option("--figures", a->figures, "folder for bifurcation_<system>_<parameter>.png");
  sub.add_flag("--no-render", a->no_render, "write the gnuplot script and data only");
  return [a] { return run_continue(*a); };
});

}  // namespace
}  // namespace hopper::cli
