#include "hopper/experiments/figure_scripts.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <iomanip>
#include <limits>
#include <optional>
#include <sstream>

#include "hopper/common/message_text.hpp"
#include "hopper/experiments/paper_reference.hpp"

namespace hopper {

std::string gnuplot_quoted(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '\'') out += '\'';
    if (c != '\n') out += c;
  }
  return out;
}

namespace {

/// A number for a gnuplot script (6 significant digits).
std::string num(double v) {
  std::ostringstream s;
  s << std::setprecision(6) << v;
  return s.str();
}

/// A number for a title (3 significant digits).
std::string num3(double v) {
  std::ostringstream s;
  s << std::setprecision(3) << v;
  return s.str();
}

/// `text` shown as it is in enhanced text (a file name): ^ _ @ & ~ { } and \ escaped.
std::string enhanced_literal(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (std::strchr("^_@&~{}\\", c) != nullptr) out += '\\';
    out += c;
  }
  return out;
}

/// A name such as a_S, LIM_2 or W_CE in enhanced text, each subscript braced (a_{S}, W_{CE}).
std::string subscripts_braced(const std::string& text) {
  std::string out;
  const auto alnum = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0; };
  for (std::size_t i = 0; i < text.size(); ++i) {
    out += text[i];
    if (text[i] != '_' || i + 1 >= text.size() || !alnum(text[i + 1])) continue;
    std::size_t j = i + 1;
    while (j < text.size() && alnum(text[j])) ++j;
    out += "{" + text.substr(i + 1, j - i - 1) + "}";
    i = j - 1;
  }
  return out;
}

/// A controller's name for enhanced text: a file name (an own profile) as it is, a_S, a_H, ...
/// typeset.
std::string controller_text(const FigureController& c, const std::string& name) {
  const bool file_name = c.controller.rfind("own", 0) == 0 && !c.symmetric();
  return file_name ? enhanced_literal(name) : subscripts_braced(name);
}

/// A controller's colour: a_S blue, the P_H-only a_H and own profiles red, the robust a_H
/// green, the paper-matched purple (the same in every figure).
std::string curve_colour(const FigureController& c) {
  if (c.symmetric()) return "#1f77b4";
  if (c.controller == "robust") return "#2ca02c";
  if (c.controller == "paper") return "#9467bd";
  return "#d62728";
}

/// A controller's line style: its colour, a_S solid, the others dashed or dotted.
std::string curve_style(const FigureController& c) {
  const std::string dash = c.symmetric()              ? ""
                           : c.controller == "robust" ? "dt 4 "
                           : c.controller == "paper"  ? "dt 3 "
                                                      : "dt 2 ";
  return "lw 2 " + dash + "lc rgb '" + curve_colour(c) + "'";
}

/// A key's title for a controller (enhanced text).
std::string curve_title(const FigureController& c, const std::string& name) {
  return "title '" + gnuplot_quoted(controller_text(c, name)) + "'";
}

/// A panel's title: its system, and in a set of own profiles the profile it shows.
std::string panel_title(const FigureSet& set, const FigurePanel& p) {
  if (!set.own_profiles || p.curves.size() < 2) return p.system;
  return p.curves.back()->label + " on " + p.system;
}

/// Help lines: a light solid grid behind the data.
constexpr const char* kGrid = "set grid back lt 1 lw 1 lc rgb '#d9d9d9'\n";
/// Reference lines (the diagonal, l0): dark grey dashed.
constexpr const char* kReference = "lw 1.5 dt 2 lc rgb '#555555'";

/// The plot areas of rows x cols panels on a canvas of width x height pixels, between the
/// figure's margins and `hgap`/`vgap` pixels apart (room for tic labels, axis labels, panel
/// titles and, at the bottom, the figure's key). Every panel is placed by its margins, so
/// panels, insets and the key can share the canvas.
struct PanelGrid {
  int width = 0, height = 0, rows = 1, cols = 1;
  double left = 80, right = 20, bottom = 110, top = 70, hgap = 100, vgap = 95;

  double panel_width() const { return (width - left - right - (cols - 1) * hgap) / cols; }
  double panel_height() const { return (height - top - bottom - (rows - 1) * vgap) / rows; }
  double x0(int c) const { return left + c * (panel_width() + hgap); }
  double y0(int r) const { return height - top - r * (panel_height() + vgap) - panel_height(); }
  /// gnuplot margins putting the plot area at [x0, x1] x [y0, y1] (pixels from bottom left).
  std::string box(double x0, double x1, double y0, double y1) const {
    return "set lmargin at screen " + num(x0 / width) + "\nset rmargin at screen " +
           num(x1 / width) + "\nset bmargin at screen " + num(y0 / height) +
           "\nset tmargin at screen " + num(y1 / height) + "\n";
  }
  /// The margins of panel (r, c), counted from the top left.
  std::string at(int r, int c) const {
    return box(x0(c), x0(c) + panel_width(), y0(r), y0(r) + panel_height());
  }
};

/// Rows of a key of `entries` in `columns` columns.
int key_rows(std::size_t entries, int columns) {
  const auto c = static_cast<std::size_t>(std::max(1, columns));
  return static_cast<int>((entries + c - 1) / c);
}

/// Pixels below the panels that a figure key of `entries` in `columns` columns takes.
double key_room(std::size_t entries, int columns) { return 20.0 * key_rows(entries, columns) + 16; }

/// The figure's key: an empty plot over the canvas whose key, at the bottom (key_room) in at
/// most `columns` columns, names `samples` (plot elements that draw nothing, "NaN with lines
/// ... title '...'"). Clears what the panels set that it would draw.
std::string figure_key(const PanelGrid& g, const std::vector<std::string>& samples, int columns) {
  const double y = 8 + 10.0 * key_rows(samples.size(), columns);
  std::ostringstream k;
  k << "unset title\nunset xlabel\nunset ylabel\nunset arrow\nunset object\nunset label\n"
       "unset logscale\nunset colorbox\nunset grid\nunset border\nunset tics\nunset parametric\n"
       "set size noratio\n"
    << g.box(0, g.width, 0, g.height) << "set xrange [0:1]\nset yrange [0:1]\n"
    << "set key at screen 0.5," << num(y / g.height) << " center center horizontal maxcols "
    << std::max(1, columns) << " Left reverse samplen 3 spacing 1.2 width 2 noopaque nobox\nplot ";
  for (std::size_t i = 0; i < samples.size(); ++i) k << (i ? ", " : "") << samples[i];
  k << "\n";
  return k.str();
}

/// The key samples of the controllers drawn in `panels`, once each, in drawing order.
std::vector<std::string> controller_samples(const std::vector<FigurePanel>& panels,
                                            bool cycle_names) {
  std::vector<std::string> samples;
  for (const FigurePanel& p : panels) {
    for (const FigureController* c : p.curves) {
      const std::string name =
          c->controller == "asym" ? (cycle_names ? "a_H (P_H only)" : "a_H") : c->label;
      const std::string s = "NaN with lines " + curve_style(*c) + " " + curve_title(*c, name);
      if (std::find(samples.begin(), samples.end(), s) == samples.end()) samples.push_back(s);
    }
  }
  return samples;
}

/// The table written to `path`, or none.
const Table* find_table(const FigureSet& set, const std::string& path) {
  for (const auto& [name, table] : set.tables)
    if (name == path) return &table;
  return nullptr;
}

/// Touch-down and take-off time of a hop cycle (t, y, force, a, stance): its first and last
/// stance sample; none without a stance.
std::optional<std::pair<double, double>> stance_interval(const Table* cycle) {
  if (cycle == nullptr) return std::nullopt;
  std::optional<std::pair<double, double>> stance;
  for (const std::vector<double>& row : cycle->rows) {
    if (row.size() < 5 || row[4] < 0.5) continue;
    if (!stance) stance = std::make_pair(row[0], row[0]);
    stance->second = row[0];
  }
  return stance;
}

/// gnuplot xtics naming each controller of fig. 9 ("a_S hill-hill" at its index) from the
/// legend the figure set writes ("<index>: <label> <system>" per line).
std::string lim_projection_xtics(const std::string& legend) {
  std::istringstream in(legend);
  std::string tics;
  for (std::string line; std::getline(in, line);) {
    const auto colon = line.find(": ");
    if (colon == std::string::npos) continue;
    tics += (tics.empty() ? "" : ", ") +
            ("'" + gnuplot_quoted(line.substr(colon + 2)) + "' " + line.substr(0, colon));
  }
  const int last = static_cast<int>(std::count(legend.begin(), legend.end(), '\n')) - 1;
  return "set xrange [-0.6:" + std::to_string(last) + ".6]\nset xtics rotate by 35 right (" + tics +
         ")\n";
}

/// Collects each figure's script (name, body, size in pixels).
struct Scripts {
  std::vector<FigureScript>* out;
  void operator()(const std::string& name, const std::string& script, int width, int height) const {
    out->push_back({name, script, width, height});
  }
};

/// Fig. 5: cycles (rows y, F, a; a column per panel), the stance phase of each curve between
/// thin lines of its colour at touch-down and take-off; one key below the panels.
void draw_cycles(const FigureSet& set, const Scripts& draw) {
  const std::vector<FigurePanel> panels = set.panels(false);
  const int n = static_cast<int>(panels.size());
  PanelGrid g;
  g.width = std::max(700, 350 * n);
  g.height = 1000;
  g.rows = 3;
  g.cols = n;
  g.left = 80;
  g.right = 20;
  g.top = 80;
  g.hgap = 48;
  g.vgap = 30;
  std::vector<std::string> samples = controller_samples(panels, true);
  samples.push_back("NaN with lines lw 1.5 dt (6,4) lc rgb '#555555' title 'touch-down, take-off'");
  const int key_columns = g.width / 330;
  g.bottom = 70 + key_room(samples.size(), key_columns);
  std::ostringstream f5;
  f5 << "set multiplot title \"Hopping cycle from the apex: y, F and a against t\\n"
        "dashed lines in the colour of a curve mark its touch-down and take-off, the stance "
        "phase between\"\n"
     << kGrid << "set xtics 0.1\nunset key\n";
  const char* rows5[3][2] = {{"2", "y [m]"}, {"($3/1000)", "F [kN]"}, {"4", "a [1]"}};
  for (int r = 0; r < 3; ++r) {
    for (int i = 0; i < n; ++i) {
      const FigurePanel& p = panels[i];
      f5 << g.at(r, i) << "unset arrow\n";
      if (r == 0)
        f5 << "set title '" << gnuplot_quoted(panel_title(set, p)) << "' noenhanced\n";
      else
        f5 << "unset title\n";
      f5 << (r == 2 ? "set xlabel 't [s]'\n" : "unset xlabel\n")
         << (i == 0 ? "set ylabel '" + std::string(rows5[r][1]) + "'\n" : "unset ylabel\n");
      for (const FigureController* c : p.curves) {
        const auto stance =
            stance_interval(find_table(set, figure_data_path("cycle", c->system, c->controller)));
        if (!stance) continue;
        for (double t : {stance->first, stance->second})
          f5 << "set arrow from " << num(t) << ", graph 0 to " << num(t)
             << ", graph 1 nohead back lw 1.5 dt (6,4) lc rgb '" << curve_colour(*c) << "'\n";
      }
      f5 << "plot ";
      for (std::size_t k = 0; k < p.curves.size(); ++k) {
        const FigureController& c = *p.curves[k];
        f5 << (k ? ", " : "") << "'" << figure_data_path("cycle", c.system, c.controller)
           << "' every ::1 using 1:" << rows5[r][0] << " with lines " << curve_style(c)
           << " notitle";
      }
      f5 << "\n";
    }
  }
  f5 << figure_key(g, samples, key_columns);
  draw("fig5_cycles", f5.str(), g.width, g.height);
}

/// The return map's fixed points, stable ones filled blue, unstable ones open red (each on
/// a white disc, so a curve beneath does not hide it).
std::string fixed_point_marks(const std::string& file) {
  const std::string fp = "'" + file + "' every ::1";
  return ", " + fp + " using 1:($3 > 0.5 ? $1 : 1/0) with points pt 7 ps 1.6 lc rgb '#1f77b4' " +
         "notitle, " + fp + " using 1:($3 > 0.5 ? $1 : 1/0) with points pt 6 ps 1.6 lw 1 " +
         "lc rgb 'black' notitle, " + fp +
         " using 1:($3 < 0.5 ? $1 : 1/0) with points pt 7 ps 1.5 lc rgb 'white' notitle, " + fp +
         " using 1:($3 < 0.5 ? $1 : 1/0) with points pt 6 ps 1.6 lw 2.5 lc rgb '#d62728' notitle";
}

/// Figs. 6 and 7: a panel per system of `kind` curves (fig. 6: with the diagonal and the
/// fixed points on it; a fixed point crowded into the corner at l0 gets a zoomed inset); one
/// key below the panels.
void draw_grid(const FigureSet& set, const Scripts& draw, const std::string& name,
               const std::string& title, const std::string& kind, const std::string& xlabel,
               const std::string& ylabel, bool diagonal) {
  const std::vector<FigurePanel> panels = set.panels(true);
  const int n = static_cast<int>(panels.size());
  PanelGrid g;
  g.rows = n > 3 ? 2 : 1;
  g.cols = (n + g.rows - 1) / g.rows;
  g.width = std::max(700, 500 * g.cols);
  g.height = g.rows == 2 ? 950 : 560;
  std::vector<std::string> samples = controller_samples(panels, false);
  if (diagonal) {
    samples.push_back("NaN with lines " + std::string(kReference) + " title 'y_{n+1} = y_{n}'");
    samples.push_back(
        "NaN with points pt 7 ps 1.6 lc rgb '#1f77b4' title 'stable fixed point (filled)'");
    samples.push_back(
        "NaN with points pt 6 ps 1.6 lw 2.5 lc rgb '#d62728' title 'unstable fixed point "
        "(open)'");
  }
  const int key_columns = g.width / 260;
  g.bottom = 80 + key_room(samples.size(), key_columns);
  std::ostringstream b;
  b << "set multiplot title '" << title << "'\n" << kGrid << "unset key\n";
  for (int i = 0; i < n; ++i) {
    const FigurePanel& p = panels[i];
    const int r = i / g.cols, col = i % g.cols;
    b << g.at(r, col) << "unset object\nunset arrow\nset autoscale\nset title '"
      << gnuplot_quoted(panel_title(set, p)) << "' noenhanced\nset xlabel '" << xlabel
      << "'\nset ylabel '" << ylabel << "'\nset format '% h'\nset tics font ',10'\n"
      << "set title font '' offset 0,0\n";
    std::string curves;
    for (std::size_t k = 0; k < p.curves.size(); ++k) {
      const FigureController& c = *p.curves[k];
      curves += std::string(k ? ", " : "") + "'" + figure_data_path(kind, c.system, c.controller) +
                "' every ::1 using 1:2 with lines " + curve_style(c) + " notitle";
    }
    if (!diagonal) {
      b << "plot " << curves << "\n";
      continue;
    }
    std::string marks;
    for (const FigureController* c : p.curves)
      marks += fixed_point_marks(figure_data_path("fixedpoints", p.system, c->controller));
    const std::string body = curves + ", x with lines " + kReference + " notitle" + marks;
    // A fixed point within 3 % of the map's span of its lower end (l0) hides in the corner
    // where the curves and the diagonal meet: an inset zooms there.
    double lo = std::numeric_limits<double>::infinity(), hi = -lo, crowded = lo;
    for (const FigureController* c : p.curves) {
      if (const Table* m = find_table(set, figure_data_path(kind, c->system, c->controller)))
        for (const auto& row : m->rows) lo = std::min(lo, row[0]), hi = std::max(hi, row[0]);
    }
    for (const FigureController* c : p.curves) {
      if (const Table* f =
              find_table(set, figure_data_path("fixedpoints", p.system, c->controller)))
        for (const auto& row : f->rows)
          if (row[0] - lo < 0.03 * (hi - lo)) crowded = std::min(crowded, row[0]);
    }
    if (!std::isfinite(crowded)) {
      b << "plot " << body << "\n";
      continue;
    }
    // The zoom: from l0 to three times the fixed point's rise above it, tics at a 1-2-5 step.
    const double z0 = std::floor(lo * 1000) / 1000;
    const double span = std::max(3 * (crowded - z0), 0.005);
    const double decade = std::pow(10.0, std::floor(std::log10(span / 2.5)));
    double tic = 10 * decade;
    for (double f : {5.0, 2.0, 1.0})
      if (decade * f >= span / 2.5) tic = decade * f;
    const double z1 = z0 + std::ceil(span / tic - 1e-9) * tic;
    b << "set object 1 rect from " << num(z0) << "," << num(z0) << " to " << num(z1) << ","
      << num(z1) << " front fs empty border lc rgb 'black' lw 1\nplot " << body << "\n";
    // The inset in the emptier of the panel's upper left and lower right, on a white ground
    // covering its tic labels: the fewest curve samples (maps and diagonal) fall there.
    double ylo = lo, yhi = hi;
    std::vector<std::pair<double, double>> curve_points;
    for (const FigureController* c : p.curves)
      if (const Table* m = find_table(set, figure_data_path(kind, c->system, c->controller)))
        for (const auto& row : m->rows) {
          curve_points.emplace_back(row[0], row[1]);
          ylo = std::min(ylo, row[1]), yhi = std::max(yhi, row[1]);
        }
    for (int k = 0; k <= 200; ++k)
      curve_points.emplace_back(lo + (hi - lo) * k / 200, lo + (hi - lo) * k / 200);
    struct Spot {
      double fx0, fx1, fy0, fy1;
    };
    const Spot spots[2] = {{0.15, 0.56, 0.70, 0.97}, {0.58, 0.97, 0.12, 0.44}};
    const auto crowding = [&](const Spot& s) {
      int count = 0;
      for (const auto& [x, y] : curve_points) {
        const double fx = (x - lo) / (hi - lo), fy = (y - ylo) / (yhi - ylo);
        count += fx > s.fx0 - 0.12 && fx < s.fx1 + 0.02 && fy > s.fy0 - 0.1 && fy < s.fy1 + 0.08;
      }
      return count;
    };
    const Spot& spot = crowding(spots[0]) <= crowding(spots[1]) ? spots[0] : spots[1];
    const double pw = g.panel_width(), ph = g.panel_height();
    const double x0 = g.x0(col) + spot.fx0 * pw, x1 = g.x0(col) + spot.fx1 * pw;
    const double y0 = g.y0(r) + spot.fy0 * ph, y1 = g.y0(r) + spot.fy1 * ph;
    b << "unset object\n"
      << "set object 2 rect from screen " << num((x0 - 44) / g.width) << ","
      << num((y0 - 17) / g.height) << " to screen " << num((x1 + 4) / g.width) << ","
      << num((y1 + 4) / g.height) << " behind fc rgb 'white' fs solid 1.0 border lc rgb '#888888'\n"
      << g.box(x0, x1, y0, y1) << "set xrange [" << num(z0) << ":" << num(z1) << "]\nset yrange ["
      << num(z0) << ":" << num(z1) << "]\nunset title\nunset xlabel\nunset ylabel\n"
      << "set label 3 'zoom' at graph 0.04, graph 0.86 left font ',8' front\n"
      << "set format '%.3f'\nset tics font ',7'\nset xtics " << num(tic) << "\nset ytics "
      << num(tic) << "\nplot " << body
      << "\nunset object\nunset label\nset xtics autofreq\nset ytics autofreq\n";
  }
  b << figure_key(g, samples, key_columns);
  draw(name, b.str(), g.width, g.height);
}

/// Fig. 8: hysteresis shrinking over successive cycles.
void draw_hysteresis(const FigureSet& set, const Scripts& draw) {
  const std::string label = set.own_profiles ? enhanced_literal(set.hysteresis_label)
                                             : subscripts_braced(set.hysteresis_label);
  std::ostringstream f8;
  f8 << "set multiplot layout 1,2 title 'Successive cycles from a perturbed apex, "
     << gnuplot_quoted(label) << "'\n"
     << kGrid << "set xlabel 'contraction l_{0} - y [m]'\nset ylabel 'F [N]'\n"
     << "set palette defined (1 '#d62728', 6 '#1f77b4')\nset cbrange [1:6]\nset cblabel 'hop'\n"
     << "set cbtics 1\n";
  for (const char* which : {"above", "below"}) {
    const bool above = std::string(which) == "above";
    f8 << "set title 'start "
       << (above ? FigurePolicy::hysteresis_above : FigurePolicy::hysteresis_below) << " m "
       << (above ? "above" : "below") << " y^{*}'\nplot 'data/hysteresis_" << which
       << ".csv' every ::1 using 2:3:1 with lines lw 2 palette notitle\n";
  }
  draw("fig8_hysteresis", f8.str(), 1300, 550);
}

/// gnuplot function `name`(i): 1 for the indices in `indices`, else 0.
std::string index_set(const std::string& name, const std::vector<int>& indices) {
  std::string body;
  for (int i : indices) body += (body.empty() ? "" : " || ") + ("i == " + std::to_string(i));
  return name + "(i) = " + (body.empty() ? "0" : body) + "\n";
}

/// Fig. 9: LIM hyperspheres projected on y, a pair of bars per named controller; a LIM that
/// reaches the edge of its LIM box (Table 3; LIM1's lower y edge is l0) is only a lower bound
/// of the controller's (reports.cpp: limited_by_box), drawn hatched and named so in the key.
void draw_lim_projection(const FigureSet& set, const Scripts& draw) {
  std::vector<int> bound1, bound2;
  double l0 = 1.0;
  if (!set.controllers.empty()) l0 = set.controllers.front().ctl.model->params().l0;
  const LimOptions box;  // the figure set's LIM runs use the default box (Table 3)
  if (const Table* lims = find_table(set, "data/lim_projection.csv")) {
    for (const std::vector<double>& row : lims->rows) {
      const auto i = static_cast<std::size_t>(row[0]);
      if (i >= set.controllers.size()) continue;
      const double y = row[1], l0_i = set.controllers[i].ctl.model->params().l0;
      const double r1 = std::min(y - l0_i, box.y_hi - y);
      const double r2 = std::min({y, box.y_hi - y, -box.ta_lo, box.ta_hi});
      if (row[2] >= r1 * (1 - 1e-9)) bound1.push_back(static_cast<int>(i));
      if (row[3] >= r2 * (1 - 1e-9)) bound2.push_back(static_cast<int>(i));
    }
  }
  std::ostringstream f9;
  f9 << "set title 'LIM_{1} and LIM_{2} of "
     << (set.own_profiles ? "the profiles and a_{S}" : "the paper controllers")
     << ", projected on y around the periodic orbit y^{*}'\n"
     << kGrid << "set ylabel 'y [m]'\nset xlabel 'controller'\n"
     << "set key outside right top vertical Left reverse samplen 2 spacing 1.3 width 1\n"
     << (set.own_profiles ? "set bmargin 14\nset lmargin 24\nset xtics noenhanced\n"
                          : "set bmargin 8\nset lmargin 12\n")
     << lim_projection_xtics(set.lim_projection_legend) << index_set("bound1", bound1)
     << index_set("bound2", bound2);
  const std::string data = "'data/lim_projection.csv' every ::1";
  const auto bars = [&](const std::string& shift, int column, const std::string& colour,
                        const std::string& bound, const std::string& lim, bool lower_bounds) {
    const std::string col = "$" + std::to_string(column);
    std::string s = data + " using ($1" + shift + "):2:(0.1):(" + bound + "($1) ? 1/0 : " + col +
                    ") with boxxyerror lc rgb '" + colour +
                    "' lw 1.5 fs transparent solid 0.45 border lc rgb '" + colour + "' title '" +
                    lim + "'";
    if (lower_bounds)
      s += ", " + data + " using ($1" + shift + "):2:(0.1):(" + bound + "($1) ? " + col +
           " : 1/0) with boxxyerror lc rgb '" + colour + "' lw 1.5 fs pattern 4 border lc rgb '" +
           colour + "' title '" + lim + ": a lower bound only (at the LIM box edge)'";
    return s;
  };
  f9 << "plot " << bars("-0.12", 3, "#1f77b4", "bound1", "LIM_{1}", !bound1.empty()) << ", "
     << bars("+0.12", 4, "#d62728", "bound2", "LIM_{2}", !bound2.empty()) << ", " << data
     << " using 1:2:(0.27):(0) with boxxyerror fs empty lc rgb 'black' lw 2 "
        "title 'periodic orbit y^{*}', "
     << num(l0) << " with lines " << kReference << " title 'touch-down height l_{0}'\n";
  draw("fig9_lim_projection", f9.str(), 1250, 600);
}

/// A trajectory's fate in words, for a title.
std::string fate_words(HopStatus fate) {
  switch (fate) {
    case HopStatus::apex:
      return "keeps hopping";
    case HopStatus::fell:
      return "falls to the ground";
    case HopStatus::stuck_in_stance:
      return "stuck in stance";
    case HopStatus::integration_failure:
      return "integration failure";
  }
  return to_string(fate);
}

/// Fig. 10: trajectories started inside and outside the LIM2 circle (left: the y-t_a plane,
/// square; right: y(t)); one key below the panels.
void draw_lim2_trajectories(const FigureSet& set, const Scripts& draw) {
  if (set.lim2_panels.empty()) return;
  const int n = static_cast<int>(set.lim2_panels.size());
  PanelGrid g;
  g.width = 1300;
  g.height = 500 * n + 40;
  g.rows = n;
  g.cols = 1;
  g.left = 90;
  g.top = 70;
  const std::vector<std::string> samples = {
      "NaN with lines lw 1.5 lc rgb 'black' title 'LIM_{2} circle'",
      "NaN with points pt 1 ps 2 lw 2 lc rgb 'black' title 'fixed point'",
      "NaN with linespoints pt 7 ps 1.5 lw 2 lc rgb 'blue' title 'start inside and its y(t)'",
      "NaN with linespoints pt 7 ps 1.5 lw 2 lc rgb 'red' title 'start outside and its y(t)'"};
  g.bottom = 80 + key_room(samples.size(), 4);
  const double side = g.panel_height(), right0 = g.left + side + 110;
  std::ostringstream f10;
  f10 << "set multiplot title 'Trajectories started inside and just outside the LIM_{2} "
         "circle'\n"
      << kGrid << "unset key\n";
  for (int i = 0; i < n; ++i) {
    const Lim2Panel& p = set.lim2_panels[i];
    const LimPoint& fp = p.fixed_point;
    const std::string& base = p.data_prefix;
    const double R = p.lim2;
    const double reach = 1.25 * std::max({R, std::hypot(p.outside[0] - fp[0], p.outside[1] - fp[1]),
                                          std::hypot(p.inside[0] - fp[0], p.inside[1] - fp[1])});
    const std::string who =
        (set.own_profiles ? enhanced_literal(p.controller) : subscripts_braced(p.controller)) +
        " " + p.system;
    const double y0 = g.y0(i), y1 = y0 + side;
    f10 << g.box(g.left, g.left + side, y0, y1) << "unset label\nset title '" << gnuplot_quoted(who)
        << ": the y-t_{a} plane, LIM_{2} = " << num3(R) << "'\n"
        << "set xlabel 'y [m]'\nset ylabel 't_{a} [s]'\nset xrange [" << num(fp[0] - reach) << ":"
        << num(fp[0] + reach) << "]\nset yrange [" << num(fp[1] - reach) << ":"
        << num(fp[1] + reach) << "]\nset label 1 '' at " << num(fp[0]) << "," << num(fp[1])
        << " point pt 1 ps 2 lw 2 lc rgb 'black' front\nset parametric\nset trange [0:2*pi]\n"
        << "plot " << num(fp[0]) << "+" << num(R) << "*cos(t), " << num(fp[1]) << "+" << num(R)
        << "*sin(t) with lines lw 1.5 lc rgb 'black' notitle, '" << base
        << "_starts.csv' every ::1 using 1:($3 > 0.5 ? $2 : 1/0) with points pt 7 ps 1.5 lc rgb "
           "'blue' notitle, '"
        << base
        << "_starts.csv' every ::1 using 1:($3 < 0.5 ? $2 : 1/0) with points pt 7 ps 1.5 lc rgb "
           "'red' notitle\n"
        << "unset parametric\nset autoscale\nunset label\n"
        << g.box(right0, g.width - g.right, y0, y1) << "set title 'y(t): from inside "
        << fate_words(p.fate_inside) << ", from outside " << fate_words(p.fate_outside) << "'\n"
        << "set xlabel 't [s]'\nset ylabel 'y [m]'\n"
        << "plot '" << base
        << "_inside.csv' every ::1 using 1:2 with lines lw 2 lc rgb 'blue' notitle, '" << base
        << "_outside.csv' every ::1 using 1:2 with lines lw 2 lc rgb 'red' notitle\n";
  }
  f10 << figure_key(g, samples, 4);
  draw("fig10_lim2_trajectories", f10.str(), g.width, g.height);
}

/// Viridis (perceptually uniform), nine stops.
constexpr const char* kViridis =
    "set palette defined (0 '#440154', 1 '#472c7a', 2 '#3b518b', 3 '#2c718e', 4 '#21908d', "
    "5 '#27ad81', 6 '#5cc863', 7 '#aadc32', 8 '#fde725')\n";

/// Fig. 11: the P_H-LIM2_verified fronts (colour: W_CE, one scale for every panel) with every
/// controller marked; one colour bar and one key for the figure.
void draw_pareto(const FigureSet& set, const Scripts& draw) {
  if (set.pareto_systems.empty()) return;
  double w_max = 0;
  for (const std::string& sys : set.pareto_systems)
    if (const Table* front = find_table(set, "data/pareto_" + sys + "_front.csv"))
      for (const auto& row : front->rows)
        if (row.size() > 2 && std::isfinite(row[2])) w_max = std::max(w_max, row[2]);
  // The scale's top: the largest W_CE rounded up to a fifth of its power of ten.
  const double step = w_max > 0 ? std::pow(10.0, std::floor(std::log10(w_max))) / 5 : 1;
  const double cb_top = std::max(step, std::ceil(w_max / step) * step);
  const int n = static_cast<int>(set.pareto_systems.size());
  PanelGrid g;
  g.rows = n > 3 ? 2 : 1;
  g.cols = (n + g.rows - 1) / g.rows;
  g.width = 1500;
  g.height = g.rows == 2 ? 980 : 580;
  g.right = 130;
  g.bottom = 85 + key_room(6, 3);
  std::ostringstream f11;
  f11 << "set multiplot title 'Height against verified robustness: the front (colour: W_{CE}, "
         "one scale for all panels) and every controller'\n"
      << kGrid
      << "set logscale y\nset xlabel 'P_{H} [1]'\nset ylabel 'LIM_{2} verified [1]'\n"
         "set format y '%g'\nset cblabel 'W_{CE} [J]'\n"
      << kViridis << "set cbrange [0:" << num(cb_top) << "]\nset format cb '%g'\nunset key\n"
      << "set colorbox user origin screen " << num((g.width - g.right + 25) / g.width)
      << ", screen " << num(g.bottom / g.height) << " size screen " << num(22.0 / g.width)
      << ", screen " << num((g.height - g.top - g.bottom) / g.height) << "\n";
  struct Mark {
    const char *filled, *outline, *colour, *name;
  };
  const Mark marks[5] = {{"7", "6", "#1f77b4", "a_{S}"},
                         {"5", "4", "#d62728", "a_{H} (P_{H} only)"},
                         {"9", "8", "#2ca02c", "robust a_{H}"},
                         {"13", "12", "#9467bd", "paper-matched a_{H}"},
                         {"3", "", "black", "paper a_{H} at its Table 2 LIM_{2}"}};
  for (int i = 0; i < n; ++i) {
    const std::string& sys = set.pareto_systems[i];
    f11 << g.at(i / g.cols, i % g.cols) << "set title '" << sys << "' noenhanced\n"
        << (i == 0 ? "" : "unset colorbox\n") << "plot ";
    const std::string front = "data/pareto_" + sys + "_front.csv";
    const bool has_front = set.has_table(front);
    if (has_front)
      f11 << "'" << front << "' every ::1 using 1:2:3 with points pt 7 ps 0.9 palette notitle";
    const std::string markers = "'data/pareto_" + sys + "_markers.csv' every ::1";
    for (int k = 0; k < 5; ++k) {
      const std::string pick = " using 1:($3 == " + std::to_string(k) + " ? $2 : 1/0)";
      f11 << (k || has_front ? ", " : "") << markers << pick << " with points pt "
          << marks[k].filled << " ps 2 lc rgb '" << marks[k].colour << "' notitle";
      if (*marks[k].outline != '\0')
        f11 << ", " << markers << pick << " with points pt " << marks[k].outline
            << " ps 2 lw 1 lc rgb 'black' notitle";
    }
    f11 << "\n";
  }
  std::vector<std::string> samples = {
      "NaN with points pt 7 ps 0.9 lc rgb '#21908d' title 'front member (colour: W_{CE})'"};
  for (const Mark& m : marks)
    samples.push_back("NaN with points pt " + std::string(m.filled) + " ps 2 lc rgb '" + m.colour +
                      "' title '" + m.name + "'");
  f11 << figure_key(g, samples, 3);
  draw("fig11_pareto", f11.str(), g.width, g.height);
}

}  // namespace

std::vector<FigureScript> figure_scripts(const FigureSet& set) {
  std::vector<FigureScript> out;
  const Scripts draw{&out};
  draw_cycles(set, draw);
  draw_grid(set, draw, "fig6_return_maps", "Apex return maps", "returnmap", "y_n [m]",
            "y_{n+1} [m]", true);
  draw_grid(set, draw, "fig7_force_contraction", "Force against contraction on the periodic orbit",
            "loop", "contraction l_0 - y [m]", "F [N]", false);
  draw_hysteresis(set, draw);
  draw_lim_projection(set, draw);
  draw_lim2_trajectories(set, draw);
  draw_pareto(set, draw);
  return out;
}

}  // namespace hopper
