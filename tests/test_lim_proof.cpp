// The proven LIM1 (analysis/lim_proof.hpp, docs/proof.md): the set enclosure of the apex map
// holds the point enclosures of its ends and a difference quotient; prove_lim1 stays below the
// verified LIM1 and reaches most of it; its certificate passes the checker and a tampered one
// does not; a start inside the proven ball converges.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>

#include "hopper/activation/symmetric_design.hpp"
#include "hopper/analysis/apex_enclosure.hpp"
#include "hopper/analysis/lim_proof.hpp"
#include "hopper/analysis/return_map.hpp"
#include "hopper/analysis/verified_lim.hpp"
#include "hopper/experiments/paper_reference.hpp"

using namespace hopper;

namespace {

struct System {
  std::string name;
  HopperModel model;
  std::shared_ptr<const Activation> activation;
  double y_star;
};

const std::vector<System>& systems() {
  static const std::vector<System> v = [] {
    std::vector<System> out;
    for (const auto& s : paper_table2()) {
      HopperModel model(Parameters{}, s.fl, s.fv);
      SymmetricDesign d = design_symmetric(model);
      if (!d.ok()) continue;
      out.push_back({"a_S " + model.name(), model, d.activation, d.y0});
    }
    return out;
  }();
  return v;
}

}  // namespace

TEST(LimProofSet, TheSetEnclosureHoldsItsEndsAndItsSlope) {
  for (const System& s : systems()) {
    for (double half : {1e-6, 1e-5}) {
      for (double offset : {0.0, -0.01, 0.03}) {
        const double lo = s.y_star + offset - half, hi = s.y_star + offset + half;
        const auto t0 = std::chrono::steady_clock::now();
        const ApexSetEnclosure e = enclose_apex_return_set(s.model, *s.activation, lo, hi);
        const double ms =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count();
        const ApexEnclosure a = enclose_apex_return(s.model, *s.activation, lo);
        const ApexEnclosure b = enclose_apex_return(s.model, *s.activation, hi);
        const double true_width = std::fabs(b.next_apex_hi - a.next_apex_lo);
        std::printf(
            "%-22s [%.4f, %.4f] %-8s w %.3g (direct %.3g, ends %.3g) P' [%.4f, %.4f] "
            "dq %.4f %d steps %.1f ms %s\n",
            s.name.c_str(), lo, hi, to_string(e.status).c_str(), e.width(), e.direct_width,
            true_width, e.slope_lo, e.slope_hi, (b.next_apex_lo - a.next_apex_lo) / (hi - lo),
            e.steps, ms, e.reason.c_str());
        if (!e.proven() || !a.proven() || !b.proven()) continue;
        EXPECT_LE(e.image_lo, a.next_apex_lo);
        EXPECT_GE(e.image_hi, a.next_apex_hi);
        EXPECT_LE(e.image_lo, b.next_apex_lo);
        EXPECT_GE(e.image_hi, b.next_apex_hi);
        const double dq = (b.next_apex_lo - a.next_apex_lo) / (hi - lo);
        EXPECT_LE(e.slope_lo, dq + 1e-6);
        EXPECT_GE(e.slope_hi, dq - 1e-6);
      }
    }
  }
}

namespace {

/// The proof's budget in the suite (the suite is near its 5-minute limit): a number of boxes,
/// not seconds, so that the result is the same on any machine (the time bound is only a safety
/// net); the benchmark (bench/bench_lim_proof.cpp) runs it longer.
LimProofOptions suite_options() {
  LimProofOptions o;
  o.max_boxes = 60;
  o.max_seconds = 120;
  return o;
}

}  // namespace

TEST(LimProof, StaysBelowTheVerifiedLimAndItsCertificateIsAccepted) {
  std::size_t proven = 0;
  for (const System& s : systems()) {
    const LimProofResult r = prove_lim1(s.model, *s.activation, s.y_star, suite_options());
    VerifiedLimOptions v;
    v.lim.dimension = 1;
    const double verified = compute_verified_lim(s.model, *s.activation, s.y_star, v).lim;
    std::printf(
        "%-22s r_proof %.6f  LIM1_verified %.6f (%.1f %%)  T [%.7f, %.7f] |P'| <= %.4f "
        "%ld boxes %ld enclosures %.1f s  lower gap %.4g\n",
        s.name.c_str(), r.r_proof, verified, 100 * r.r_proof / verified, r.trap_lo, r.trap_hi,
        r.contraction, r.boxes, r.enclosures, r.seconds, r.lower_gap);
    for (const std::string& why : r.unproven) std::printf("    %s\n", why.c_str());
    if (!r.proven) continue;  // reported above; r_proof = 0 is no claim
    ++proven;
    // A proof above the truth is a bug. The verified radius is certified to its resolution
    // (1e-4 m) only: on constant-linear, bounded by the unstable orbit near 1.02794 m, a long
    // proof reaches 0.05790 against a verified 0.05784 (docs/proof.md).
    EXPECT_LE(r.r_proof, verified + v.resolution[0]) << s.name;
    EXPECT_GT(r.contraction, 0.0);
    EXPECT_LT(r.contraction, 1.0);
    const LimProofCheck c = check_lim_proof_certificate(r.certificate, s.model, *s.activation);
    EXPECT_TRUE(c.accepted) << s.name << ": " << c.reason;
    std::printf("    proof-check: %s in %.2f s (%ld boxes)\n", c.accepted ? "accepted" : "rejected",
                c.seconds, c.boxes);
  }
  // Within the suite's 60 boxes every a_S proves its trapping interval (measured: 26-44 boxes).
  EXPECT_EQ(proven, systems().size());
}

TEST(LimProof, ATamperedCertificateIsRejected) {
  const System& s = systems().front();
  const LimProofOptions o = suite_options();
  const LimProofResult r = prove_lim1(s.model, *s.activation, s.y_star, o);
  ASSERT_TRUE(r.proven);
  ASSERT_GT(r.certificate.at("boxes").size(), 2u);
  ASSERT_TRUE(check_lim_proof_certificate(r.certificate, s.model, *s.activation).accepted);
  // A chain box shrunk: the cover breaks.
  nlohmann::json shrunk = r.certificate;
  nlohmann::json& last = shrunk["boxes"].back();
  const double lo = last["box"][0].get<double>(), hi = last["box"][1].get<double>();
  last["box"] = {lo + 0.25 * (hi - lo), hi - 0.25 * (hi - lo)};
  const LimProofCheck a = check_lim_proof_certificate(shrunk, s.model, *s.activation);
  EXPECT_FALSE(a.accepted);
  // An enclosure narrowed.
  nlohmann::json narrowed = r.certificate;
  nlohmann::json& first = narrowed["boxes"][0];
  const double i_lo = first["image"][0].get<double>(), i_hi = first["image"][1].get<double>();
  first["image"] = {i_lo + 0.3 * (i_hi - i_lo), i_hi};
  const LimProofCheck b = check_lim_proof_certificate(narrowed, s.model, *s.activation);
  EXPECT_FALSE(b.accepted);
  // T widened.
  nlohmann::json widened = r.certificate;
  widened["trap"]["interval"][1] = widened["trap"]["interval"][1].get<double>() + 1e-3;
  const LimProofCheck c = check_lim_proof_certificate(widened, s.model, *s.activation);
  EXPECT_FALSE(c.accepted);
  std::printf("rejected: %s | %s | %s\n", a.reason.c_str(), b.reason.c_str(), c.reason.c_str());
}

TEST(LimProof, AStartInsideTheProvenBallConverges) {
  const System& s = systems().front();
  const LimProofResult r = prove_lim1(s.model, *s.activation, s.y_star, suite_options());
  ASSERT_TRUE(r.proven);
  for (double f : {-0.9, -0.5, 0.5, 0.9}) {
    double y = s.y_star + f * r.r_proof;
    for (int hop = 0; hop < 400; ++hop) {
      const ApexReturn e = apex_return(s.model, *s.activation, y);
      ASSERT_TRUE(e.ok);
      y = e.next_apex;
    }
    EXPECT_NEAR(y, s.y_star, 1e-6) << "start y* + " << f << " r_proof";
  }
}

namespace {

/// Exit status and stdout of `hopper ARGS` (stderr to a file beside).
std::pair<int, std::string> run_cli(const std::string& args) {
  const std::string cmd = std::string(HOPPER_CLI_PATH) + " " + args + " 2>" + ::testing::TempDir() +
                          "lim_proof_stderr.txt";
  std::string out;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (pipe == nullptr) return {-1, out};
  char buf[4096];
  while (fgets(buf, sizeof buf, pipe)) out += buf;
  const int raw = pclose(pipe);
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, out};
}

}  // namespace

TEST(LimProofCli, TheCertificateOfLimProofPassesProofCheck) {
  const std::string cert =
      ::testing::TempDir() + "lim_proof_cli_" + std::to_string(getpid()) + ".json";
  const auto [status, out] = run_cli(
      "--json lim --method proof --fl constant --fv linear --proof-boxes 60 --certificate " + cert);
  ASSERT_EQ(status, 0) << out;
  const nlohmann::json report = nlohmann::json::parse(out);
  EXPECT_EQ(report.at("method"), "proof");
  EXPECT_GT(report.at("r_proof").get<double>(), 0.0);
  EXPECT_EQ(report.at("certificate"), cert);
  EXPECT_EQ(run_cli("proof-check " + cert).first, 0);
  // Tampered: T widened, rejected (exit 1); not a certificate (exit 2).
  nlohmann::json doc;
  std::ifstream(cert) >> doc;
  doc["trap"]["interval"][1] = doc["trap"]["interval"][1].get<double>() + 1e-3;
  const std::string bad = cert + ".tampered.json";
  std::ofstream(bad) << doc.dump();
  EXPECT_EQ(run_cli("proof-check " + bad).first, 1);
  std::ofstream(bad) << "{\"format\": \"something else\"}";
  EXPECT_EQ(run_cli("proof-check " + bad).first, 2);
  EXPECT_EQ(run_cli("proof-check " + cert + ".missing").first, 2);
  // LIM2 is not proven yet: refused as bad input.
  EXPECT_EQ(run_cli("lim --method proof --dim 2").first, 2);
  // A method's options are refused by the others.
  EXPECT_EQ(run_cli("lim --method verified --certificate " + cert).first, 2);
}
