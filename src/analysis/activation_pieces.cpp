#include "activation_pieces.hpp"

#include <algorithm>
#include <limits>

namespace hopper {

bool ActivationPieces::build(const Activation& activation, std::string& why) {
  const PiecewiseCubic* curve = activation.curve();
  if (curve == nullptr || curve->empty()) {
    why = "no piecewise-cubic form";
    return false;
  }
  const double inf = std::numeric_limits<double>::infinity();
  clamped_ = activation.clamps_curve();
  periodic_ = activation.extension() == Extension::periodic;
  window_start_ = activation.window_start();
  window_end_ = activation.window_end();
  const std::vector<double>& knots = curve->knots();
  const auto& coef = curve->coefficients();
  // Activation::value evaluates the curve at t clamped to the window, extending its end
  // pieces if the window is wider than the knots.
  std::vector<double> cuts{window_start_};
  for (double k : knots) {
    if (k > window_start_ && k < window_end_) cuts.push_back(k);
  }
  cuts.push_back(window_end_);
  auto cubic_piece = [&](double t) {
    // The knot interval [t_i, t_(i+1)) holding t (the end pieces extended).
    std::size_t i =
        static_cast<std::size_t>(std::upper_bound(knots.begin(), knots.end(), t) - knots.begin());
    i = i == 0 ? 0 : i - 1;
    i = std::min(i, coef.size() - 1);
    Piece p;
    p.origin = Interval(knots[i]);
    p.width = Interval(knots[i + 1]) - Interval(knots[i]);
    p.coef = coef[i];
    return p;
  };
  starts_.clear();
  ends_.clear();
  pieces_.clear();
  Piece before = cubic_piece(window_start_);
  before.held = true;
  before.value = cubic_at(before, window_start_);
  starts_.push_back(-inf);
  ends_.push_back(window_start_);
  pieces_.push_back(before);
  for (std::size_t j = 0; j + 1 < cuts.size(); ++j) {
    starts_.push_back(cuts[j]);
    ends_.push_back(cuts[j + 1]);
    pieces_.push_back(cubic_piece(cuts[j]));
  }
  Piece after = cubic_piece(window_end_);
  after.held = true;
  after.value = cubic_at(after, window_end_);
  starts_.push_back(window_end_);
  ends_.push_back(inf);
  pieces_.push_back(after);
  return true;
}

int ActivationPieces::find(double lo, double hi) const {
  if (periodic_ && (lo < window_start_ || hi >= window_end_)) return -2;
  const std::size_t i = static_cast<std::size_t>(
      std::upper_bound(starts_.begin(), starts_.end(), lo) - starts_.begin() - 1);
  if (hi >= ends_[i]) return -1;
  return static_cast<int>(i);
}

int ActivationPieces::at(double t) const {
  return static_cast<int>(std::upper_bound(starts_.begin(), starts_.end(), t) - starts_.begin() -
                          1);
}

Interval ActivationPieces::cubic_at(const Piece& p, double t) const {
  const Interval s = (Interval(t) - p.origin) / p.width;
  return ((Interval(p.coef[3]) * s + p.coef[2]) * s + p.coef[1]) * s + p.coef[0];
}

ActivationSeries ActivationPieces::series(int i, double lo, double hi) const {
  const Piece& p = pieces_[static_cast<std::size_t>(i)];
  if (p.held) return {p.value, Interval(0.0), Interval(0.0), Interval(0.0)};
  // The series at the point lo, then shifted by tau in [0, hi - lo]:
  // a_m(lo + tau) = sum_(j >= m) binom(j, m) b_j tau^(j - m).
  const Interval s = (Interval(lo) - p.origin) / p.width;
  const Interval c1(p.coef[1]), c2(p.coef[2]), c3(p.coef[3]);
  const Interval inv_w = Interval(1.0) / p.width;
  std::array<Interval, 4> b;
  b[0] = cubic_at(p, lo);
  b[1] = (c1 + s * (Interval(2.0) * c2 + Interval(3.0) * c3 * s)) * inv_w;
  b[2] = (c2 + Interval(3.0) * c3 * s) * inv_w * inv_w;
  b[3] = c3 * inv_w * inv_w * inv_w;
  if (hi == lo) return b;
  const Interval tau(0.0, (Interval(hi) - Interval(lo)).upper());
  ActivationSeries a;
  a[0] = b[0] + tau * (b[1] + tau * (b[2] + tau * b[3]));
  a[1] = b[1] + tau * (Interval(2.0) * b[2] + Interval(3.0) * tau * b[3]);
  a[2] = b[2] + Interval(3.0) * tau * b[3];
  a[3] = b[3];
  return a;
}

Interval ActivationPieces::values(int i, double lo, double hi) const {
  const Piece& p = pieces_[static_cast<std::size_t>(i)];
  if (p.held) return p.value;
  const Interval c1(p.coef[1]), c2(p.coef[2]), c3(p.coef[3]);
  auto s_of = [&](const Interval& t) { return (t - p.origin) / p.width; };
  auto slope = [&](const Interval& s) {  // da/ds
    return c1 + s * (Interval(2.0) * c2 + Interval(3.0) * c3 * s);
  };
  // A part where the slope's sign is known has the range of its ends; an undecided part (about
  // a zero of the slope, e.g. at a node where a PCHIP profile peaks at 1) is halved, within a
  // budget of evaluations, and at the end bounded by the second-order form about its midpoint.
  int budget = 400;
  Interval out = cubic_at(p, lo);
  struct Part {
    double a, b;
  };
  std::vector<Part> todo;
  constexpr int kParts = 16;
  for (int k = kParts; k >= 1; --k) {
    const double a = lo + (hi - lo) * (k - 1) / kParts;
    const double b = k == kParts ? hi : lo + (hi - lo) * k / kParts;
    if (b > a) todo.push_back({a, b});
  }
  while (!todo.empty()) {
    const Part part = todo.back();
    todo.pop_back();
    const Interval span(part.a, part.b);
    const Interval d = slope(s_of(span));
    if (d.lower() >= 0 || d.upper() <= 0) {
      out = hull(out, hull(cubic_at(p, part.a), cubic_at(p, part.b)));
      continue;
    }
    const double mid = part.a + 0.5 * (part.b - part.a);
    if (--budget > 0 && mid > part.a && mid < part.b) {
      todo.push_back({mid, part.b});
      todo.push_back({part.a, mid});
      continue;
    }
    // a(t) in a(m) + a'(m) (t - m) + a''(span) (t - m)^2 / 2, in s.
    const Interval sm = s_of(Interval(mid)), ds = s_of(span) - sm;
    const Interval curvature = Interval(2.0) * c2 + Interval(6.0) * c3 * s_of(span);
    out = hull(out, cubic_at(p, mid) + slope(sm) * ds + curvature * square(ds) / Interval(2.0));
  }
  return out;
}

}  // namespace hopper
