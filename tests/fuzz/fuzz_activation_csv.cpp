// libFuzzer target: an activation CSV's text through parse_activation_csv (BOM, header,
// rows, ranges) and the tabulated profile built from it, evaluated inside and outside its
// window. Only InputError is an expected outcome; error messages must stay one clipped line.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "hopper/activation/tabulated_profile.hpp"
#include "hopper/common/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    hopper::CsvTable t = hopper::parse_activation_csv(text, "fuzz.csv");
    for (auto interp : {hopper::Interpolation::linear, hopper::Interpolation::pchip}) {
      hopper::TabulatedProfile p(t.t, t.a, interp);
      for (double x : {t.t.front() - 1, t.t.front(), 0.5 * (t.t.front() + t.t.back()), t.t.back(),
                       t.t.back() + 1}) {
        const double v = p.value(x);
        if (!(v >= 0 && v <= 1)) std::abort();  // an activation lies in [0, 1]
        (void)p.derivative(x);
      }
    }
  } catch (const hopper::InputError& e) {
    const std::string m = e.what();
    if (m.find('\n') != std::string::npos || m.size() > 600) std::abort();  // one clipped line
  }
  return 0;
}
