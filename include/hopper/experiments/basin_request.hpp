#pragma once
// What `hopper basin` and Python's hopper.basin ask for, as plain values (the plane and the
// grid as text, the ranges, the hop budget), and the one place that turns them into the
// library's BasinOptions: the grid text "NxM" (or "N" on plane y), what a 1-D plane refuses,
// the grid's size limits. Errors name the request field ("plane", "grid", "y_range",
// "v_range", "hops"), which each front end spells its own way.
#include <optional>
#include <string>
#include <utility>

#include "hopper/analysis/basin.hpp"
#include "hopper/common/interrupt.hpp"

namespace hopper {

struct BasinRequest {
  std::string plane = "y-ta";  ///< y-ta | y-ydot | y
  /// "NxM" points along (y, second axis), or "N" on plane y; default BasinOptions' grid
  std::string grid = std::to_string(BasinOptions{}.nx) + "x" + std::to_string(BasinOptions{}.ny);
  std::optional<std::pair<double, double>> y_range;  ///< [m]; default from BasinOptions
  std::optional<std::pair<double, double>> v_range;  ///< t_a [s] or ydot [m/s], 2-D planes
  int hops = BasinOptions{}.max_hops;                ///< hops per trajectory, in [1, 100000]
  int threads = BasinOptions{}.threads;              ///< 0: the CPUs this process may use
  bool wide_lanes = false;                           ///< SimulationOptions::wide_lanes
  Interrupt interrupt;

  /// The validated options; throws InputError naming the field.
  BasinOptions options() const;
};

/// "NxM" -> (N, M), or "N" -> (N, 1) when `one_d` (plane y). Throws InputError ("grid").
std::pair<int, int> parse_basin_grid(const std::string& text, bool one_d);

}  // namespace hopper
