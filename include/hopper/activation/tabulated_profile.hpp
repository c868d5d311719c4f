#pragma once
// A profile given as a table of points (t_s, a), e.g. a measured or hand-made activation
// loaded from CSV. Window = [t_first, t_last]; interpolated linearly (default) or by PCHIP;
// extended outside the window by the base-class rule (hold by default).
//
// CSV format (tidy, units in the column names): a header row naming the columns, at least `t_s` and
// `a` (other columns are ignored), then one row per point: times increasing (by >= 1e-9 s), values
// in [0, 1], finite numbers, at least two rows. Empty lines and lines starting with '#' are
// skipped; a UTF-8 byte-order mark is accepted. At most kMaxTablePoints rows and lines of at
// most 4096 bytes. Every violation is an InputError naming the file and the line, with any
// quoted text from the file clipped to 80 printable characters.
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "hopper/activation/nodal_profile.hpp"
#include "hopper/model/activation.hpp"

namespace hopper {

constexpr std::size_t kMaxTablePoints = 1000000;
constexpr double kMaxTableTime = 1e6;  ///< |t_s| [s]

class TabulatedProfile final : public Activation {
 public:
  /// Throws InputError (fewer than two points, unsorted times, values outside [0, 1]).
  TabulatedProfile(std::vector<double> t, std::vector<double> a,
                   Interpolation interpolation = Interpolation::linear,
                   Extension extension = Extension::hold, std::string source = "");

  std::string kind() const override { return "tabulated"; }
  /// {"kind": "tabulated", "points": {"t_s": [...], "a": [...]}, "interpolation": ...,
  ///  "source": file name, window fields}
  nlohmann::json to_json() const override;
  static std::shared_ptr<TabulatedProfile> from_json(const nlohmann::json& j);

  const std::vector<double>& times() const { return curve_.times(); }
  const std::vector<double>& values() const { return curve_.values(); }
  Interpolation interpolation() const { return curve_.interpolation(); }
  const std::string& source() const { return source_; }

 protected:
  const std::vector<double>& interior_breakpoints() const override { return nodes_inside_; }
  const std::vector<double>& interior_kinks() const override { return kinks_; }

 private:
  InterpolatedCurve curve_;
  std::vector<double> nodes_inside_, kinks_;
  std::string source_;
};

/// Points of a CSV table (see the format above); throws InputError "file:line: problem".
struct CsvTable {
  std::vector<double> t, a;
};
CsvTable read_activation_csv(const std::string& path);
/// The same from the text of a file; `source` names it in messages.
CsvTable parse_activation_csv(std::string_view text, const std::string& source);

/// A profile from a CSV file (read_activation_csv + TabulatedProfile).
std::shared_ptr<TabulatedProfile> load_activation_csv(
    const std::string& path, Interpolation interpolation = Interpolation::linear,
    Extension extension = Extension::hold);

/// True if `path` ends in ".csv" (case-insensitive): callers loading a profile can route
/// such paths to load_activation_csv instead of read_profile_file.
bool is_csv_path(const std::string& path);

}  // namespace hopper
