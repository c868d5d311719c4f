#pragma once
// A first-order jet of intervals: an enclosure of a quantity and of its derivative with respect
// to one parameter (the start height of a set of starts), x + eps x' with eps^2 = 0. The Taylor
// recurrences of stance_taylor.hpp are ring operations, so run over jets they give the series
// of the solution and of its sensitivity at once (the variational equation, docs/proof.md).
// Every operation is the interval one, so outward rounding carries over.
#include "hopper/analysis/interval.hpp"

namespace hopper {

struct Jet {
  Interval v;       ///< the value
  Interval d{0.0};  ///< its derivative with respect to the parameter
  Jet() = default;
  Jet(const Interval& value) : v(value) {}  // NOLINT: a constant is a jet (implicit on purpose)
  Jet(const Interval& value, const Interval& derivative) : v(value), d(derivative) {}
};

inline Jet operator+(const Jet& a, const Jet& b) { return {a.v + b.v, a.d + b.d}; }
inline Jet operator-(const Jet& a, const Jet& b) { return {a.v - b.v, a.d - b.d}; }
inline Jet operator-(const Jet& a) { return {-a.v, -a.d}; }
inline Jet operator*(const Jet& a, const Jet& b) { return {a.v * b.v, a.v * b.d + a.d * b.v}; }
inline Jet operator/(const Jet& a, const Jet& b) {
  const Interval q = a.v / b.v;
  return {q, (a.d - q * b.d) / b.v};
}
inline Jet& operator+=(Jet& a, const Jet& b) { return a = a + b; }
inline Jet& operator-=(Jet& a, const Jet& b) { return a = a - b; }
inline Jet exp(const Jet& a) {
  const Interval e = exp(a.v);
  return {e, e * a.d};
}

/// The value part (the identity on intervals): what guards and step sizes look at.
inline const Interval& value_of(const Interval& x) { return x; }
inline const Interval& value_of(const Jet& x) { return x.v; }
inline Interval& value_ref(Interval& x) { return x; }
inline Interval& value_ref(Jet& x) { return x.v; }

/// Both parts of a inside b (the Picard test of the extended system).
inline bool strictly_inside(const Jet& a, const Jet& b) {
  return strictly_inside(a.v, b.v) && strictly_inside(a.d, b.d);
}
inline Jet hull(const Jet& a, const Jet& b) { return {hull(a.v, b.v), hull(a.d, b.d)}; }
/// Two enclosures of the same jet: both parts intersected (may be empty: check with empty()).
inline Jet intersect(const Jet& a, const Jet& b) {
  return {intersect(a.v, b.v), intersect(a.d, b.d)};
}
inline bool empty(const Jet& a) { return empty(a.v) || empty(a.d); }

}  // namespace hopper
