// libFuzzer target: a profile file's text through the depth-limited JSON reader, the profile
// checks and the rebuild of its activation (which read_profile_file does), then a few
// evaluations of the activation. Only InputError (bad input) and ComputationError (a valid
// profile that cannot be built, e.g. a muscle too weak to hop) are expected outcomes.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "hopper/activation/profile_io.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/json_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    hopper::LoadedProfile p =
        hopper::profile_from_document(hopper::parse_json_text(text, "profile file 'fuzz'"), "fuzz");
    const hopper::HopperModel model = p.system.model();
    const auto a = hopper::activation_from_json(p.document["activation"], model);
    for (double t : {-1.0, 0.0, 0.1, 0.25, 0.5, 3.0}) {
      const double v = a->value(t);
      if (!(v >= 0 && v <= 1)) std::abort();  // an activation lies in [0, 1]
      (void)a->derivative(t);
    }
    (void)a->to_json().dump();
  } catch (const hopper::InputError&) {
  } catch (const hopper::ComputationError&) {
  }
  return 0;
}
