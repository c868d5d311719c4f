#include "hopper/experiments/figure_data.hpp"

#include "hopper/analysis/monodromy.hpp"
#include "hopper/analysis/periodic_orbit.hpp"

namespace hopper {
namespace {

/// Collects samples into a table through a row-maker.
template <class MakeRow>
class TableSink : public TrajectorySink {
 public:
  TableSink(Table& table, double dt, MakeRow make) : table_(table), make_(make) { sample_dt = dt; }
  void add(double t, const State& z, Phase phase, double a, double force) override {
    make_(table_, t, z, phase, a, force);
  }

 private:
  Table& table_;
  MakeRow make_;
};

template <class MakeRow>
TableSink<MakeRow> make_sink(Table& table, double dt, MakeRow make) {
  return TableSink<MakeRow>(table, dt, make);
}

}  // namespace

Table hop_cycle_table(const HopperModel& model, const Activation& activation, double y_star,
                      double dt) {
  Table t{{"t", "y", "force", "a", "stance"}, {}};
  auto sink =
      make_sink(t, dt, [](Table& tb, double time, const State& z, Phase ph, double a, double f) {
        tb.add({time, z.y, f, a, ph == Phase::stance ? 1.0 : 0.0});
      });
  next_apex(model, activation, section_state(y_star), {}, &sink);
  return t;
}

Table return_map_table(const HopperModel& model, const Activation& activation, double y_lo,
                       double y_hi, int points) {
  Table t{{"y", "next_apex"}, {}};
  const ReturnMapScan scan = scan_return_map(model, activation, y_lo, y_hi, points);
  for (std::size_t i = 0; i < scan.y0.size(); ++i)
    if (scan.returns[i].ok) t.add({scan.y0[i], scan.returns[i].next_apex});
  return t;
}

Table fixed_point_table(const HopperModel& model, const Activation& activation, double y_lo,
                        double y_hi, int points) {
  Table t{{"y_star", "floquet", "stable"}, {}};
  for (const auto& fp : find_fixed_points(model, activation, y_lo, y_hi, points)) {
    const Monodromy m = compute_monodromy(model, activation, fp.y);
    const double mu = m.ok() ? m.floquet : fp.slope;
    t.add({fp.y, mu, is_asymptotically_stable(mu) ? 1.0 : 0.0});
  }
  return t;
}

Table force_contraction_table(const HopperModel& model, const Activation& activation, double y_star,
                              double dt) {
  const double l0 = model.params().l0;
  Table t{{"contraction", "force"}, {}};
  auto sink = make_sink(t, dt, [l0](Table& tb, double, const State& z, Phase ph, double, double f) {
    if (ph == Phase::stance) tb.add({l0 - z.y, f});
  });
  next_apex(model, activation, section_state(y_star), {}, &sink);
  return t;
}

Table successive_loops_table(const HopperModel& model, const Activation& activation, double y_start,
                             int hops, double dt) {
  const double l0 = model.params().l0;
  Table t{{"hop", "contraction", "force"}, {}};
  State z = section_state(y_start);
  for (int h = 1; h <= hops; ++h) {
    auto sink =
        make_sink(t, dt, [l0, h](Table& tb, double, const State& s, Phase ph, double, double f) {
          if (ph == Phase::stance) tb.add({static_cast<double>(h), l0 - s.y, f});
        });
    const Hop hop = next_apex(model, activation, z, {}, &sink);
    if (hop.status != HopStatus::apex) break;
    z = apex_reset(hop.end);
  }
  return t;
}

TrajectoryTable trajectory_table(const HopperModel& model, const Activation& activation,
                                 const State& start, int hops, double dt) {
  TrajectoryTable out{{{"t", "y", "ta"}, {}}, HopStatus::apex};
  auto sink =
      make_sink(out.table, dt, [](Table& tb, double time, const State& z, Phase, double, double) {
        tb.add({time, z.y, z.ta});
      });
  out.fate = simulate(model, activation, start, hops, {}, &sink).status;
  return out;
}

}  // namespace hopper
