#pragma once
// Muscle activation a(t_a) in [0, 1] as a function of the controller time t_a (eq. 11).
// Every profile is defined on a window [t_start, t_end] and extended outside it by a rule
// (DESIGN.md "Activations"): `hold` keeps the end values (the default; matters for
// perturbed states with negative or late t_a), `periodic` repeats the window.
// Subclasses implement the profile inside the window only.
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace hopper {

enum class Extension { hold, periodic };
Extension parse_extension(const std::string& name);  ///< throws InputError
std::string to_string(Extension e);

class Activation {
 public:
  virtual ~Activation() = default;

  /// a(t_a) in [0, 1].
  double value(double ta) const { return value_inside(to_window(ta)); }
  /// da/dt_a (zero outside the window under `hold`).
  double derivative(double ta) const;
  /// Smallest t_a > ta at which a(t_a) is not smooth (window ends, interior kinks such as
  /// node times); +inf if none. The stance integrator never steps across one.
  double next_breakpoint(double ta) const;

  double window_start() const { return t_start_; }
  double window_end() const { return t_end_; }
  Extension extension() const { return extension_; }
  void set_extension(Extension e) { extension_ = e; }

  /// Short kind name stored in profile files ("symmetric", "nodal", "tabulated", ...).
  virtual std::string kind() const = 0;
  /// Full description, enough to rebuild the profile (see activation/profile_io.hpp).
  virtual nlohmann::json to_json() const = 0;

 protected:
  Activation(double t_start, double t_end, Extension extension);
  virtual double value_inside(double t) const = 0;       ///< t in [t_start, t_end]
  virtual double derivative_inside(double t) const = 0;  ///< t in [t_start, t_end]
  /// Kinks strictly inside the window, ascending.
  virtual const std::vector<double>& interior_breakpoints() const = 0;

  /// Maps any t_a into the window according to the extension rule (inline: the stance
  /// right-hand side calls it several times per step).
  double to_window(double ta) const {
    if (extension_ == Extension::hold)
      return ta < t_start_ ? t_start_ : (ta > t_end_ ? t_end_ : ta);
    return periodic_window(ta);
  }
  double periodic_window(double ta) const;
  nlohmann::json window_json() const;
  /// For profiles whose window is known only after construction work (a_S).
  void set_window(double t_start, double t_end);

 private:
  double t_start_, t_end_;
  Extension extension_;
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
