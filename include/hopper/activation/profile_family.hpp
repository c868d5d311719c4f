#pragma once
// A profile family: a parameterised set of activation profiles over one window, what a search
// varies. A family maps a parameter vector x inside its box bounds to a profile, names its
// parameters (columns of a Pareto CSV) and projects any profile onto its parameters (to seed a
// search with known controllers, e.g. the system's a_S or a saved baseline).
//   nodal        n node values of a(t) (NodalProfile)                           [0, 1]^n
//   stimulation  n node values of a stimulation u(t), or k pulses (base, then onset, duration,
//                level per pulse), through excitation-activation dynamics (StimulationProfile)
//   bump         baseline, peak, onset, width and the peak's position in the bump as a fraction
//                of the width (BumpProfile); the bump is cut to end inside the window
// Families are immutable: make() is safe from many threads.
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "hopper/activation/nodal_profile.hpp"
#include "hopper/model/activation.hpp"
#include "hopper/model/activation_dynamics.hpp"

namespace hopper {

enum class FamilyKind { nodal, stimulation, bump };
FamilyKind parse_family(const std::string& name);  ///< throws InputError
std::string to_string(FamilyKind f);

struct FamilyOptions {
  FamilyKind family = FamilyKind::nodal;
  int nodes = 12;       ///< nodes of a(t) (nodal) or of u(t) (stimulation without pulses)
  double window = 0.5;  ///< T_w [s]
  Interpolation interpolation = Interpolation::pchip;
  Extension extension = Extension::hold;
  int pulses = 0;  ///< stimulation: 0 = nodal u(t); k >= 1 = k on/off pulses
  ActivationDynamics dynamics;
  double min_width = 0.02;  ///< bump: shortest bump, and shortest rise and fall [s]

  std::string check() const;  ///< empty if valid, otherwise what is wrong
  void validate() const;      ///< throws InputError with check()'s message
  nlohmann::json to_json() const;
};

class ProfileFamily {
 public:
  virtual ~ProfileFamily() = default;
  const FamilyOptions& options() const { return options_; }
  std::string name() const { return to_string(options_.family); }
  double window() const { return options_.window; }

  virtual std::size_t dimension() const = 0;
  virtual std::vector<std::string> parameter_names() const = 0;
  /// Lower and upper bounds of every parameter.
  virtual std::pair<std::vector<double>, std::vector<double>> bounds() const = 0;
  /// The profile of x (each entry clipped to its bounds, NaN -> lower bound). Throws InputError if
  /// x has the wrong size.
  virtual std::shared_ptr<Activation> make(const std::vector<double>& x) const = 0;
  /// Parameters (inside the bounds) whose profile approximates `a` on the window.
  virtual std::vector<double> project(const Activation& a) const = 0;
  /// x clipped to the bounds (NaN -> lower bound); throws InputError for a wrong size.
  std::vector<double> clip(const std::vector<double>& x) const;

 protected:
  explicit ProfileFamily(FamilyOptions options) : options_(std::move(options)) {}

 private:
  FamilyOptions options_;
};

/// The family described by `options` (validated; throws InputError).
std::shared_ptr<const ProfileFamily> make_family(const FamilyOptions& options);

}  // namespace hopper
