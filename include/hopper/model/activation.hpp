#pragma once
// Muscle activation a(t_a) in [0, 1] as a function of the controller time t_a (eq. 11).
// Every profile is defined on a window [t_start, t_end] and extended outside it by a rule
// (docs/decisions.md, "Model"): `hold` keeps the end values (the default; matters for
// perturbed states with negative or late t_a), `periodic` repeats the window.
// Subclasses implement the profile inside the window only; a profile that is a piecewise
// cubic (all of the library's) hands that curve to the base class, which then evaluates it
// inline without a virtual call (the stance right-hand side asks for a(t_a) at every stage).
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "hopper/model/piecewise_cubic.hpp"

namespace hopper {

enum class Extension { hold, periodic };
Extension parse_extension(const std::string& name);  ///< throws InputError
std::string to_string(Extension e);

class Activation {
 public:
  virtual ~Activation() = default;

  /// a(t_a) in [0, 1].
  [[gnu::always_inline]] double value(double ta) const {
    const double t = to_window(ta);
    if (has_curve_) return clamp_ ? clamp_unit(curve_.value_within(t)) : curve_.value_within(t);
    return value_inside(t);
  }
  /// da/dt_a (zero outside the window under `hold`).
  double derivative(double ta) const {
    if (extension_ == Extension::hold && (ta < t_start_ || ta > t_end_)) return 0.0;
    const double t = to_window(ta);
    return has_curve_ ? curve_.derivative(t) : derivative_inside(t);
  }
  /// a and da/dt_a together (one lookup).
  void evaluate(double ta, double& a, double& da) const {
    if (!has_curve_) {
      a = value(ta);
      da = derivative(ta);
      return;
    }
    curve_.evaluate(to_window(ta), a, da);
    if (clamp_) a = clamp_unit(a);
    if (extension_ == Extension::hold && (ta < t_start_ || ta > t_end_)) da = 0.0;
  }
  /// Smallest t_a > ta at which a(t_a) is not smooth (window ends, interior nodes of the
  /// profile); +inf if none.
  double next_breakpoint(double ta) const { return next_of(ta, interior_breakpoints()); }
  /// Smallest t_a > ta at which a or da/dt_a jumps (window ends, node times of a linear
  /// profile, the a_S breakpoint under a Hill f_v); +inf if none. The stance integrator
  /// never steps across one; the C1 nodes of a cubic (PCHIP, the a_S table) need no
  /// restart and are not kinks.
  double next_kink(double ta) const { return next_of(ta, interior_kinks()); }

  /// The piecewise cubic the profile is inside its window (nullptr for a profile without one),
  /// and whether its values are clamped to [0, 1]: what a validated integrator needs to take
  /// a(t_a) as exact polynomials piece by piece.
  const PiecewiseCubic* curve() const { return has_curve_ ? &curve_ : nullptr; }
  bool clamps_curve() const { return clamp_; }

  double window_start() const { return t_start_; }
  double window_end() const { return t_end_; }
  double window() const { return t_end_ - t_start_; }  ///< the window's length [s]
  Extension extension() const { return extension_; }
  void set_extension(Extension e) { extension_ = e; }

  /// Short kind name stored in profile files ("symmetric", "nodal", "tabulated", ...).
  virtual std::string kind() const = 0;
  /// Full description, enough to rebuild the profile (see activation/profile_io.hpp).
  virtual nlohmann::json to_json() const = 0;

 protected:
  Activation(double t_start, double t_end, Extension extension);
  /// a and a' for t in [t_start, t_end]; needed only by a profile without a curve (the
  /// defaults evaluate the curve).
  virtual double value_inside(double t) const { return curve_.value(t); }
  virtual double derivative_inside(double t) const { return curve_.derivative(t); }
  /// Non-smooth points strictly inside the window, ascending.
  virtual const std::vector<double>& interior_breakpoints() const = 0;
  /// The subset of them where a or a' jumps (default: all).
  virtual const std::vector<double>& interior_kinks() const { return interior_breakpoints(); }
  /// Lets the base class evaluate the profile itself (inside the window); `clamp` keeps
  /// values in [0, 1] against rounding of a shape-preserving interpolant.
  void set_curve(PiecewiseCubic curve, bool clamp = false) {
    curve_ = std::move(curve);
    has_curve_ = !curve_.empty();
    clamp_ = clamp;
  }

  /// Maps any t_a into the window according to the extension rule (inline: the stance
  /// right-hand side calls it several times per step).
  [[gnu::always_inline]] double to_window(double ta) const {
    if (extension_ == Extension::hold)
      return ta < t_start_ ? t_start_ : (ta > t_end_ ? t_end_ : ta);
    return periodic_window(ta);
  }
  double periodic_window(double ta) const;
  double next_of(double ta, const std::vector<double>& inner) const;
  static double clamp_unit(double a) { return a < 0 ? 0.0 : (a > 1 ? 1.0 : a); }
  nlohmann::json window_json() const;
  /// For profiles whose window is known only after construction work (a_S).
  void set_window(double t_start, double t_end);

 private:
  double t_start_, t_end_;
  Extension extension_;
  PiecewiseCubic curve_;  ///< empty: the subclass evaluates (value_inside)
  bool has_curve_ = false;
  bool clamp_ = false;
};

/// a(t_a) = constant: the conservative reference system (eq. 7) and closed-form tests.
class ConstantActivation final : public Activation {
 public:
  explicit ConstantActivation(double a);
  std::string kind() const override { return "constant"; }
  nlohmann::json to_json() const override;

 protected:
  double value_inside(double) const override { return a_; }
  double derivative_inside(double) const override { return 0.0; }
  const std::vector<double>& interior_breakpoints() const override { return none_; }

 private:
  double a_;
  std::vector<double> none_;
};

}  // namespace hopper
