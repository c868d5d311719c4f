// Reading untrusted input: JSON with a depth limit and typed fields that name themselves,
// CSV with a byte-order mark or garbage, and the message pieces that quote such input.
#include <gtest/gtest.h>

#include <string>

#include "hopper/activation/nodal_profile.hpp"
#include "hopper/activation/profile_io.hpp"
#include "hopper/activation/tabulated_profile.hpp"
#include "hopper/common/errors.hpp"
#include "hopper/common/json_file.hpp"
#include "hopper/common/message_text.hpp"

namespace hopper {
namespace {

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(MessageText, QuotesClipAndEscape) {
  EXPECT_EQ(quote_input("abc"), "'abc'");
  EXPECT_EQ(quote_input("a\nb\x01"), "'a\\x0ab\\x01'");
  const std::string garbage(20000, '\xff');
  const std::string q = quote_input(garbage);
  EXPECT_LT(q.size(), 120u) << q;
  EXPECT_NE(q.find("(20000 bytes)"), std::string::npos) << q;
  EXPECT_EQ(short_number(1e308), "1e+308");
  EXPECT_EQ(short_number(0.058312345678), "0.0583123");
  EXPECT_EQ(one_line("two\nlines\r\n  here"), "two lines here");
  EXPECT_LE(one_line(std::string(5000, 'x')).size(), 403u);
}

TEST(JsonInput, RefusesDeepNestingWithoutRecursing) {
  const std::string deep = std::string(200000, '[') + std::string(200000, ']');
  const std::string e = error_of([&] { parse_json_text(deep, "config file 'c.json'"); });
  EXPECT_EQ(e, "config file 'c.json' is not valid JSON here: nested deeper than 64 levels");
  const std::string ok = std::string(60, '[') + std::string(60, ']');
  EXPECT_NO_THROW(parse_json_text(ok, "x"));
}

TEST(JsonInput, ParseErrorsAreOneClippedLine) {
  const std::string e = error_of([&] {
    parse_json_text("{\"a\": \"" + std::string(5000, 'z') + "\n\"}", "profile file 'p'");
  });
  EXPECT_EQ(e.rfind("profile file 'p' is not valid JSON: parse error at line 2", 0), 0u) << e;
  EXPECT_EQ(e.find('\n'), std::string::npos);
  EXPECT_LT(e.size(), 300u) << e;
  EXPECT_EQ(e.find("[json.exception"), std::string::npos) << e;
}

TEST(JsonInput, TypedFieldsNameTheirPath) {
  const auto j = nlohmann::json::parse(R"({"y_max": "high", "n": 2.5, "k": 1e308})");
  EXPECT_EQ(error_of([&] { json_number(j, "orbit", "y_max", 0, 10); }),
            "orbit.y_max must be a number in [0, 10] (got the string 'high')");
  EXPECT_EQ(error_of([&] { json_integer_or(j, "activation", "n", 4, 65536, 256); }),
            "activation.n must be an integer in [4, 65536] (got 2.5)");
  EXPECT_EQ(error_of([&] { json_number(j, "activation", "k", 1, 100); }),
            "activation.k must be a number in [1, 100] (got 1e+308)");
  EXPECT_EQ(error_of([&] { json_number(j, "", "missing", 1, 100); }),
            "missing must be a number in [1, 100] (got nothing)");
  EXPECT_EQ(json_integer_or(j, "", "absent", 4, 10, 7), 7);
}

TEST(ProfileFields, RangesBoundWhatAFileCanAskFor) {
  const HopperModel model(Parameters{}, ForceLength::constant, ForceVelocity::linear);
  auto sym = [&](const std::string& extra) {
    return nlohmann::json::parse(R"({"kind":"symmetric","kappa":1.5,"y0_m":1.08)" + extra + "}");
  };
  EXPECT_EQ(error_of([&] { activation_from_json(sym(R"(,"half_intervals":20000000)"), model); }),
            "activation.half_intervals must be an integer in [4, 65536] (got 2e+07)");
  EXPECT_EQ(error_of([&] { activation_from_json(sym(R"(,"half_intervals":1.5e9)"), model); }),
            "activation.half_intervals must be an integer in [4, 65536] (got 1.5e+09)");
  EXPECT_EQ(error_of([&] {
              activation_from_json(nlohmann::json::parse(R"({"kind":"nodal","nodes":[0,2]})"),
                                   model);
            }),
            "activation.nodes[1] must be a number in [0, 1] (got 2)");
  EXPECT_NO_THROW(activation_from_json(sym(""), model));
  // Found by fuzzing: a kappa below the admissible one made a_S exceed 1 without a word.
  EXPECT_EQ(error_of([&] {
              activation_from_json(
                  nlohmann::json::parse(R"({"kind":"symmetric","kappa":1.3,"y0_m":1.08})"), model);
            }),
            "activation.kappa = 1.3 is too small for y0_m = 1.08 m on this system: max a_S = "
            "1.12498 > 1");
}

TEST(ActivationCsv, AcceptsAByteOrderMark) {
  const CsvTable t = parse_activation_csv("\xEF\xBB\xBFt_s,a\r\n0,0.5\r\n0.5,0.7\r\n", "bom.csv");
  ASSERT_EQ(t.t.size(), 2u);
  EXPECT_DOUBLE_EQ(t.a[1], 0.7);
}

TEST(ActivationCsv, TimesTooCloseAreRefused) {
  // Found by fuzzing: points 1e-312 s apart made the PCHIP slopes overflow to a NaN activation.
  EXPECT_EQ(error_of([&] { parse_activation_csv("a,t_s\n0.1,0\n0.2,1e-312\n", "c.csv"); }),
            "c.csv:3: times must increase by at least 1e-9 s (t = 1e-312 after 0)");
  EXPECT_THROW(TabulatedProfile({0.0, 1e-12}, {0.1, 0.2}, Interpolation::pchip), InputError);
  EXPECT_THROW(NodalProfile({0.1, 0.2}, 1e-300), InputError);
}

TEST(ActivationCsv, GarbageIsClippedInTheMessage) {
  std::string garbage;
  for (int i = 0; i < 20000; ++i) garbage += static_cast<char>(0x80 + i % 100);
  const std::string e = error_of([&] { parse_activation_csv(garbage, "g.csv"); });
  EXPECT_EQ(e.rfind("g.csv:1: line longer than 4096 bytes", 0), 0u) << e;
  EXPECT_LT(e.size(), 200u) << e;
  const std::string header = error_of([&] { parse_activation_csv("\x01\x02zz\nq", "h.csv"); });
  EXPECT_EQ(header, "h.csv:1: the header must name the columns t and a (found '\\x01\\x02zz')");
}

}  // namespace
}  // namespace hopper
