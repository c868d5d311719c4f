// The LIM1 proof of lim_proof.hpp: a trapping interval of contracting boxes, then a chain of
// boxes outwards, each mapping into what is already proven; the certificate and its checker.
#include "hopper/analysis/lim_proof.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "hopper/common/errors.hpp"

namespace hopper {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string interval_text(double lo, double hi) {
  std::ostringstream s;
  s.precision(10);
  s << "[" << lo << ", " << hi << "]";
  return s.str();
}

nlohmann::json enclosure_json(const EnclosureOptions& e) {
  return {{"order", e.order},
          {"step_tolerance", e.step_tolerance},
          {"max_step", e.max_step},
          {"max_steps", e.max_steps},
          {"max_reversals", e.max_reversals},
          {"max_stance_time", e.max_stance_time}};
}

EnclosureOptions enclosure_from_json(const nlohmann::json& j) {
  EnclosureOptions e;
  e.order = j.at("order").get<int>();
  e.step_tolerance = j.at("step_tolerance").get<double>();
  e.max_step = j.at("max_step").get<double>();
  e.max_steps = j.at("max_steps").get<int>();
  e.max_reversals = j.at("max_reversals").get<int>();
  e.max_stance_time = j.at("max_stance_time").get<double>();
  return e;
}

}  // namespace

std::string LimProofOptions::check() const {
  if (!(trap_radius > 0) || !(trap_box > 0) || !(initial_width > 0) || !(min_width > 0) ||
      !(max_width >= min_width) || !(initial_width >= min_width))
    return "the proof's widths must be positive with min_width <= initial_width, max_width";
  if (max_boxes < 1 || !(max_seconds > 0)) return "max_boxes and max_seconds must be positive";
  if (!(y_max > 0)) return "y_max must be positive";
  return "";
}

LimProofResult prove_lim1(const HopperModel& model, const Activation& activation, double y_star,
                          const LimProofOptions& options) {
  const std::string bad = options.check();
  if (!bad.empty()) throw InputError("lim proof: " + bad);
  const auto t0 = Clock::now();
  LimProofResult r;
  r.y_star = y_star;
  const double l0 = model.params().l0;
  auto budget_left = [&] {
    return r.enclosures < options.max_boxes && seconds_since(t0) < options.max_seconds &&
           !options.interrupt.requested();
  };
  auto enclose = [&](double lo, double hi) {
    ++r.enclosures;
    const ApexSetEnclosure e =
        enclose_apex_return_set(model, activation, lo, hi, options.enclosure);
    r.steps += e.steps;
    return e;
  };
  if (!(y_star > l0) || !(y_star < options.y_max)) {
    r.unproven.push_back("y* is not inside the section box (l0, y_max)");
    r.seconds = seconds_since(t0);
    return r;
  }

  // y* as given may be off the fixed point by more than T's radius: a few point returns
  // (P contracts near a stable fixed point) move the centre onto it; any centre is sound,
  // since T is proven, not assumed.
  double centre = y_star;
  for (int i = 0; i < 40; ++i) {
    const ApexEnclosure e = enclose_apex_return(model, activation, centre, options.enclosure);
    r.steps += e.steps;
    if (!e.proven()) break;
    const double next = 0.5 * (e.next_apex_lo + e.next_apex_hi);
    if (!(next > l0 && next < options.y_max) || std::fabs(next - y_star) > options.trap_radius)
      break;
    centre = next;
  }

  // The trapping interval: boxes of width trap_box covering T, each with its image in T and
  // |P'| < 1 (T is an interval, so P is then a contraction of T into itself).
  double radius = options.trap_radius;
  for (int attempt = 0; attempt < 12 && !r.proven && budget_left(); ++attempt, radius *= 0.5) {
    const double lo = std::max(centre - radius, l0 + 0.5 * (centre - l0));
    const double hi = std::min(centre + radius, options.y_max);
    const int n = std::clamp(static_cast<int>(std::ceil((hi - lo) / options.trap_box)), 1, 1000);
    std::vector<LimProofBox> boxes;
    double contraction = 0;
    std::string why;
    for (int i = 0; i < n && why.empty(); ++i) {
      const double b_lo = lo + (hi - lo) * i / n;
      const double b_hi = i + 1 == n ? hi : lo + (hi - lo) * (i + 1) / n;
      const ApexSetEnclosure e = enclose(b_lo, b_hi);
      if (!e.proven()) {
        why = "T " + interval_text(lo, hi) + ": box " + interval_text(b_lo, b_hi) + " " +
              to_string(e.status) + ": " + e.reason;
      } else if (!(e.image_lo >= lo && e.image_hi <= hi)) {
        why = "T " + interval_text(lo, hi) + ": the image of " + interval_text(b_lo, b_hi) +
              " leaves it";
      } else if (!(e.slope_bound() < 1)) {
        why = "T " + interval_text(lo, hi) + ": |P'| not below 1 on " + interval_text(b_lo, b_hi);
      } else {
        contraction = std::max(contraction, e.slope_bound());
        r.widest_image = std::max(r.widest_image, e.width());
        boxes.push_back({b_lo, b_hi, e.image_lo, e.image_hi, e.slope_lo, e.slope_hi, lo, hi, true});
      }
    }
    if (!why.empty()) {
      r.unproven.push_back(why);
      continue;
    }
    r.proven = true;
    r.trap_lo = lo;
    r.trap_hi = hi;
    r.contraction = contraction;
    r.certified = boxes;
  }
  if (!r.proven) {
    if (!budget_left()) r.unproven.push_back("the budget ran out before T was proven");
    r.seconds = seconds_since(t0);
    return r;
  }
  r.unproven.clear();  // T's failed tries are not the result's reasons once T holds

  // The chain: the side nearer to y* grows first (that is what raises r_proof); a box is
  // proven when its image lies in the proven interval, else halved down to min_width.
  double proven_lo = r.trap_lo, proven_hi = r.trap_hi;
  double width_up = options.initial_width, width_down = options.initial_width;
  bool up_done = proven_hi >= options.y_max, down_done = false;
  while (!(up_done && down_done)) {
    if (!budget_left()) {
      r.unproven.push_back(options.interrupt.requested() ? "interrupted"
                                                         : "the budget (boxes or time) ran out");
      break;
    }
    const double reach_down = y_star - proven_lo, reach_up = proven_hi - y_star;
    // A side that already reaches past the other one's end adds nothing to r_proof.
    if (down_done && !up_done && reach_up >= reach_down) break;
    if (up_done && !down_done && proven_hi < options.y_max && reach_down >= reach_up) break;
    const bool up = !up_done && (down_done || reach_up <= reach_down);
    double& width = up ? width_up : width_down;
    double b_lo, b_hi;
    if (up) {
      b_lo = proven_hi;
      b_hi = std::min(proven_hi + width, options.y_max);
    } else {
      b_hi = proven_lo;
      b_lo = std::max(proven_lo - width, l0 + 0.5 * (proven_lo - l0));  // never l0 itself
    }
    const ApexSetEnclosure e = enclose(b_lo, b_hi);
    const bool inside = e.proven() && e.image_lo >= proven_lo && e.image_hi <= proven_hi;
    if (inside) {
      r.certified.push_back(
          {b_lo, b_hi, e.image_lo, e.image_hi, e.slope_lo, e.slope_hi, proven_lo, proven_hi});
      r.widest_image = std::max(r.widest_image, e.width());
      (up ? proven_hi : proven_lo) = up ? b_hi : b_lo;
      width = std::min(width * 1.5, options.max_width);
      if (up && proven_hi >= options.y_max) up_done = true;
      continue;
    }
    width *= 0.5;
    if (width < options.min_width || b_hi - b_lo < options.min_width) {
      (up ? up_done : down_done) = true;
      const std::string what = e.proven()
                                   ? "its image " + interval_text(e.image_lo, e.image_hi) +
                                         " leaves the proven " + interval_text(proven_lo, proven_hi)
                                   : to_string(e.status) + ": " + e.reason;
      r.unproven.push_back(std::string(up ? "upper" : "lower") + " side stops at " +
                           interval_text(b_lo, b_hi) + ": " + what);
    }
  }
  r.proven_lo = proven_lo;
  r.proven_hi = proven_hi;
  r.lower_gap = proven_lo - l0;
  const double up_reach =
      proven_hi >= options.y_max ? std::numeric_limits<double>::infinity() : proven_hi - y_star;
  r.r_proof = std::min(y_star - proven_lo, up_reach);
  r.boxes = static_cast<long>(r.certified.size());
  r.seconds = seconds_since(t0);
  r.certificate = lim_proof_certificate(model, activation, r, options);
  return r;
}

nlohmann::json lim_proof_certificate(const HopperModel& model, const Activation& activation,
                                     const LimProofResult& result, const LimProofOptions& options) {
  nlohmann::json boxes = nlohmann::json::array();
  for (const LimProofBox& b : result.certified) {
    boxes.push_back({{"box", {b.lo, b.hi}},
                     {"image", {b.image_lo, b.image_hi}},
                     {"slope", {b.slope_lo, b.slope_hi}},
                     {"maps_into", {b.into_lo, b.into_hi}},
                     {"trap", b.trap}});
  }
  return {
      {"format", kLimProofFormat},
      {"version", kLimProofVersion},
      {"system",
       {{"parameters", model.params().to_json()},
        {"fl", to_string(model.fl_kind())},
        {"fv", to_string(model.fv_kind())}}},
      {"activation", activation.to_json()},
      {"dimension", 1},
      {"y_star", result.y_star},
      {"r_proof", result.r_proof},
      {"y_max", options.y_max},
      {"trap",
       {{"interval", {result.trap_lo, result.trap_hi}}, {"derivative_bound", result.contraction}}},
      {"options",
       {{"enclosure", enclosure_json(options.enclosure)},
        {"trap_radius", options.trap_radius},
        {"trap_box", options.trap_box},
        {"initial_width", options.initial_width},
        {"max_width", options.max_width},
        {"min_width", options.min_width},
        {"max_boxes", options.max_boxes},
        {"max_seconds", options.max_seconds}}},
      {"boxes", boxes}};
}

LimProofCheck check_lim_proof_certificate(const nlohmann::json& cert, const HopperModel& model,
                                          const Activation& activation) {
  const auto t0 = Clock::now();
  LimProofCheck out;
  auto reject = [&](const std::string& why) {
    out.accepted = false;
    out.reason = why;
    out.seconds = seconds_since(t0);
    return out;
  };
  try {
    if (cert.at("format").get<std::string>() != kLimProofFormat)
      return reject("not a hopper-lim-proof certificate");
    if (cert.at("version").get<int>() != kLimProofVersion)
      return reject("unknown certificate version");
    const nlohmann::json& sys = cert.at("system");
    if (sys.at("parameters") != model.params().to_json() ||
        sys.at("fl").get<std::string>() != to_string(model.fl_kind()) ||
        sys.at("fv").get<std::string>() != to_string(model.fv_kind()))
      return reject("the certificate names another system");
    if (cert.at("activation") != activation.to_json())
      return reject("the certificate names another profile");
    const EnclosureOptions enclosure = enclosure_from_json(cert.at("options").at("enclosure"));
    const double y_star = cert.at("y_star").get<double>();
    const double r_proof = cert.at("r_proof").get<double>();
    const double y_max = cert.at("y_max").get<double>();
    const double trap_lo = cert.at("trap").at("interval").at(0).get<double>();
    const double trap_hi = cert.at("trap").at("interval").at(1).get<double>();
    const double l0 = model.params().l0;
    if (!(trap_lo <= y_star && y_star <= trap_hi && trap_lo > l0))
      return reject("T does not hold y* or reaches l0");
    // The boxes in order: T's first (they must tile T), then the chain, each adjacent to the
    // covered interval so that it stays one interval.
    double covered_lo = trap_lo, covered_hi = trap_lo;  // T's tiling grows from its low end
    bool in_trap = true;
    for (const nlohmann::json& b : cert.at("boxes")) {
      const double lo = b.at("box").at(0).get<double>(), hi = b.at("box").at(1).get<double>();
      const double into_lo = b.at("maps_into").at(0).get<double>();
      const double into_hi = b.at("maps_into").at(1).get<double>();
      const double img_lo = b.at("image").at(0).get<double>();
      const double img_hi = b.at("image").at(1).get<double>();
      const bool trap = b.at("trap").get<bool>();
      const std::string name = "box " + interval_text(lo, hi);
      if (!(lo > l0 && lo <= hi && hi <= y_max)) return reject(name + " is not in the box");
      if (trap && !in_trap) return reject(name + ": a T box after the chain began");
      if (!trap && in_trap) {
        if (covered_hi != trap_hi) return reject("T's boxes do not cover T");
        in_trap = false;
      }
      if (trap) {
        if (lo != covered_hi) return reject(name + ": T's boxes leave a gap");
        if (into_lo != trap_lo || into_hi != trap_hi) return reject(name + " maps outside T");
      } else {
        if (!(into_lo >= covered_lo && into_hi <= covered_hi))
          return reject(name + " maps into " + interval_text(into_lo, into_hi) +
                        ", not proven before it " + interval_text(covered_lo, covered_hi));
        if (!(hi == covered_lo || lo == covered_hi))
          return reject(name + " is not adjacent to the proven " +
                        interval_text(covered_lo, covered_hi));
      }
      if (!(img_lo >= into_lo && img_hi <= into_hi))
        return reject(name + ": its stated image is not inside what it maps into");
      const ApexSetEnclosure e = enclose_apex_return_set(model, activation, lo, hi, enclosure);
      ++out.boxes;
      if (!e.proven()) return reject(name + " is not proven: " + e.reason);
      if (!(e.image_lo >= img_lo && e.image_hi <= img_hi))
        return reject(name + ": its image " + interval_text(e.image_lo, e.image_hi) +
                      " is not inside the stated " + interval_text(img_lo, img_hi));
      if (trap && !(e.slope_bound() < 1)) return reject(name + ": |P'| is not below 1 in T");
      covered_lo = std::min(covered_lo, lo);
      covered_hi = std::max(covered_hi, hi);
    }
    if (in_trap && covered_hi != trap_hi) return reject("T's boxes do not cover T");
    const bool top = covered_hi >= y_max;
    if (!(covered_lo <= y_star - r_proof && (top || covered_hi >= y_star + r_proof)))
      return reject("the boxes do not cover [y* - r_proof, y* + r_proof] " +
                    interval_text(covered_lo, covered_hi));
  } catch (const nlohmann::json::exception& e) {
    return reject(std::string("malformed certificate: ") + e.what());
  }
  out.accepted = true;
  out.seconds = seconds_since(t0);
  return out;
}

}  // namespace hopper
