#pragma once
// Table 2 of Patko & Zelei (2024), transcribed: the reference values every comparison and
// acceptance test is measured against. f_l-f_v naming as in the paper.
#include <array>
#include <optional>
#include <string>

#include "hopper/model/force_length.hpp"
#include "hopper/model/force_velocity.hpp"

namespace hopper {

struct PaperColumn {
  double y_max, frequency, floquet, C_EL, W_CE, P_H, P_W, LIM1, LIM2, LIM3;
};

struct PaperSystem {
  ForceLength fl;
  ForceVelocity fv;
  PaperColumn symmetric;
  PaperColumn asymmetric;
  /// "fl-fv", as HopperModel::name().
  std::string name() const { return to_string(fl) + "-" + to_string(fv); }
};

inline const std::array<PaperSystem, 6>& paper_table2() {
  static const std::array<PaperSystem, 6> kTable = {{
      {ForceLength::constant,
       ForceVelocity::linear,
       {1.086, 2.00, 0.85, 1, 262, 1.086, 0.262, 0.0583, 0.0585, 0.0588},
       {1.117, 1.99, -0.93, 0.599, 336, 1.109, 0.280, 0.1174, 0.2419, 0.2415}},
      {ForceLength::linear,
       ForceVelocity::linear,
       {1.054, 2.00, 0.55, 1, 295, 1.054, 0.145, 0.0535, 0.0815, 0.0820},
       {1.111, 1.87, -0.85, 0.664, 435, 1.035, 0.204, 0.1112, 0.1364, 0.1376}},
      {ForceLength::hill,
       ForceVelocity::linear,
       {1.082, 2.00, 0.79, 1, 262, 1.082, 0.249, 0.0710, 0.0715, 0.0724},
       {1.113, 1.97, -0.41, 0.626, 337, 1.098, 0.268, 0.1129, 0.0865, 0.0865}},
      {ForceLength::constant,
       ForceVelocity::hill,
       {1.045, 2.00, 0.89, 1, 190, 1.045, 0.190, 0.0285, 0.0269, 0.0309},
       {1.075, 2.01, -0.02, 0.579, 305, 1.075, 0.198, 0.0754, 0.5440, 0.5447}},
      {ForceLength::linear,
       ForceVelocity::hill,
       {1.012, 2.00, 0.40, 1, 231, 1.012, 0.042, 0.0122, 0.0310, 0.0312},
       {1.060, 1.93, -0.53, 0.767, 400, 1.024, 0.120, 0.0601, 0.0655, 0.0662}},
      {ForceLength::hill,
       ForceVelocity::hill,
       {1.042, 2.00, 0.75, 1, 193, 1.042, 0.176, 0.0423, 0.1616, 0.1618},
       {1.071, 2.00, -0.19, 0.541, 309, 1.071, 0.183, 0.0706, 0.0381, 0.0381}},
  }};
  return kTable;
}

/// The paper's entry for a system, if it is one of the six.
inline std::optional<PaperSystem> paper_system(ForceLength fl, ForceVelocity fv) {
  for (const auto& s : paper_table2())
    if (s.fl == fl && s.fv == fv) return s;
  return std::nullopt;
}

/// Value of a measure key (y_max, frequency, floquet, C_EL, W_CE, P_H, P_W, LIM1..3).
inline std::optional<double> paper_value(const PaperColumn& c, const std::string& key) {
  if (key == "y_max") return c.y_max;
  if (key == "frequency") return c.frequency;
  if (key == "floquet") return c.floquet;
  if (key == "C_EL") return c.C_EL;
  if (key == "W_CE") return c.W_CE;
  if (key == "P_H") return c.P_H;
  if (key == "P_W") return c.P_W;
  if (key == "LIM1") return c.LIM1;
  if (key == "LIM2") return c.LIM2;
  if (key == "LIM3") return c.LIM3;
  return std::nullopt;
}

}  // namespace hopper
