#include "hopper/experiments/basin_request.hpp"

#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"

namespace hopper {

std::pair<int, int> parse_basin_grid(const std::string& s, bool one_d) {
  auto malformed = [&] {
    return InputError("grid", "malformed grid " + quote_input(s) + " (expected " +
                                  (one_d ? "e.g. 701 or 701x1" : "NxM, e.g. 201x201") + ")");
  };
  auto number = [&](const std::string& t) {
    if (t.empty() || t.size() > 7 || t.find_first_not_of("0123456789") != std::string::npos)
      throw malformed();
    return std::stoi(t);
  };
  const auto x = s.find('x');
  if (x == std::string::npos) {
    if (!one_d) throw malformed();
    return {number(s), 1};
  }
  return {number(s.substr(0, x)), number(s.substr(x + 1))};
}

BasinOptions BasinRequest::options() const {
  BasinOptions o;
  o.plane = with_field("plane", [&] { return parse_basin_plane(plane); });
  const bool one_d = o.plane == BasinPlane::y;
  const auto [nx, ny] = parse_basin_grid(grid, one_d);
  if (one_d && ny != 1)
    throw InputError("grid",
                     "plane y takes a 1-D grid (e.g. 701 or 701x1), not " + quote_input(grid));
  if (nx < 2 || (!one_d && ny < 2) || static_cast<long long>(nx) * ny > kBasinMaxPoints)
    throw InputError("grid", quote_input(grid) +
                                 " needs at least 2 points per axis and at most 5e7 points in all");
  o.nx = nx;
  o.ny = one_d ? 1 : ny;
  if (y_range) {
    if (!(y_range->first >= 0 && y_range->second > y_range->first))
      throw InputError("y_range", "the heights need 0 <= lo < hi [m]");
    o.y_lo = y_range->first;
    o.y_hi = y_range->second;
  }
  if (v_range) {
    if (one_d) throw InputError("v_range", "a second axis needs a 2-D plane (y-ta or y-ydot)");
    if (!(v_range->second > v_range->first)) throw InputError("v_range", "the range needs lo < hi");
    o.v_range = v_range;
  }
  if (hops < 1 || hops > 100000)
    throw InputError(
        "hops", "hops per trajectory must lie in [1, 100000] (got " + std::to_string(hops) + ")");
  o.max_hops = hops;
  o.threads = threads;
  o.simulation.wide_lanes = wide_lanes;
  o.interrupt = interrupt;
  o.validate();
  return o;
}

}  // namespace hopper
