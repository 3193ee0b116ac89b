// The plan reader refuses what a hand-edited plan file can hold that no planner
// writes: numbers outside a double or outside their physical range, duplicate keys,
// NUL bytes, text that is not UTF-8, documents too deep or too long, negative seeds;
// and it reads every seed a planner can record.

#include "tippick/io/plan_file.h"

#include <cstdint>
#include <limits>
#include <string>

#include <catch2/catch.hpp>

#include "tippick/errors.h"
#include "tippick/planning/limits.h"
#include "tippick/planning/printable.h"
#include "tippick/planning/verify.h"

namespace tippick {
namespace {

using Catch::Matchers::Contains;

std::string FixtureText() {
  static const std::string text =
      PlanToJson(ReadPlanFile(std::string(TIPPICK_TEST_DATA_DIR) + "/plans/beverage_container_masking_tape_pick_lift.json"));
  return text;
}

// The fixture with the first occurrence of `from` replaced by `to`.
std::string Edited(const std::string& from, const std::string& to, std::size_t skip = 0) {
  std::string text = FixtureText();
  std::size_t at = text.find(from);
  for (std::size_t i = 0; i < skip && at != std::string::npos; ++i) at = text.find(from, at + 1);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

// The fixture with the value of the `nth` "key" replaced by `value`: a number or a
// string, or for an array its first number.
std::string WithValue(const std::string& key, const std::string& value, std::size_t nth = 0) {
  std::string text = FixtureText();
  const std::string field = "\"" + key + "\": ";
  std::size_t at = text.find(field);
  for (std::size_t i = 0; i < nth && at != std::string::npos; ++i) at = text.find(field, at + 1);
  REQUIRE(at != std::string::npos);
  at = text.find_first_not_of(" \n[", at + field.size());
  const std::size_t end = text.find_first_of(",\n}", at);
  return text.replace(at, end - at, value);
}

// The message of the InputError that parsing `text` throws ("" when it parses).
std::string ErrorOf(const std::string& text) {
  try {
    ParsePlanJson(text, "p.json");
  } catch (const InputError& e) {
    CHECK(e.kind() == InputErrorKind::kInvalidData);
    return e.what();
  }
  return "";
}

TEST_CASE("plan reader: the fixture parses, and edits of it are what is tested", "[plan_file]") {
  CHECK(ErrorOf(FixtureText()).empty());
  CHECK(ErrorOf(Edited("\"mass\": 0.19", "\"mass\": 0.2")).empty());
}

TEST_CASE("plan reader: numbers outside a double name their field", "[plan_file]") {
  CHECK_THAT(ErrorOf(Edited("\"mass\": 0.19", "\"mass\": 1e400")),
             Contains("p.json: object.mass: the number 1e400 is outside the range of a double"));
  CHECK_THAT(ErrorOf(WithValue("t", "-1e999", 3)), Contains("waypoints[3].t: "));
  CHECK_THAT(ErrorOf(Edited("\"gravity\": 9.81", "\"gravity\": -1e309")), Contains("gravity: the number"));
}

TEST_CASE("plan reader: numbers outside their physical range name field, range and unit", "[plan_file]") {
  CHECK_THAT(ErrorOf(Edited("\"mass\": 0.19", "\"mass\": 1e308")), Contains("object.mass: 1e+308 is outside [0.0001, 100] kg"));
  CHECK_THAT(ErrorOf(Edited("\"mass\": 0.19", "\"mass\": 1e-308")), Contains("object.mass"));
  CHECK_THAT(ErrorOf(Edited("\"finger_radius\": 0.004", "\"finger_radius\": 1e100")), Contains("gripper.finger_radius"));
  CHECK_THAT(ErrorOf(WithValue("ground", "1e100")), Contains("friction.ground"));
  CHECK_THAT(ErrorOf(Edited("\"gravity\": 9.81", "\"gravity\": 0")), Contains("gravity: 0 is outside"));
  CHECK_THAT(ErrorOf(Edited("\"delta\": 0.059", "\"delta\": 0")), Contains("gripper.delta"));
  // The last waypoint's time, 1e4 s: longer than any replay.
  CHECK_THAT(ErrorOf(WithValue("t", "1e4", 119)), Contains("waypoints[119].t: 10000 is outside [0, 600] s"));
  CHECK_THAT(ErrorOf(WithValue("fingers", "1e300")), Contains("waypoints[0].fingers[0][0]"));
  CHECK_THAT(ErrorOf(WithValue("mu", "1e100")), Contains("waypoints[0].contacts[0].mu"));
}

TEST_CASE("plan reader: duplicate keys are refused", "[plan_file]") {
  CHECK_THAT(ErrorOf(Edited("\"status\": \"solved\"", "\"status\": \"infeasible\", \"status\": \"solved\"")),
             Contains("status: duplicate key"));
  CHECK_THAT(ErrorOf(Edited("\"t\": ", "\"t\": 0, \"t\": ", 2)), Contains("waypoints[2].t: duplicate key"));
}

TEST_CASE("plan reader: NUL bytes and text that is not UTF-8 are refused", "[plan_file]") {
  std::string nul = FixtureText() + std::string(1, '\0') + "{\"anything\": 1}";
  CHECK_THAT(ErrorOf(nul), Contains("NUL byte at offset " + std::to_string(FixtureText().size())));
  // A NUL inside the document, where nlohmann's lexer would stop.
  CHECK_THAT(ErrorOf(Edited("\"reason\": \"\"", std::string("\"reason\": \"\0\"", 13))), Contains("NUL byte"));
  const std::string bad_name = ErrorOf(Edited("\"name\": \"", "\"name\": \"\xFF\xC0\xAF"));
  CHECK_THAT(bad_name, Contains("UTF-8"));
  CHECK(IsValidUtf8(bad_name));
  CHECK(bad_name.find('\xFF') == std::string::npos);
  // Lone surrogates and code points past U+10FFFF, raw.
  CHECK_THAT(ErrorOf(Edited("\"name\": \"", "\"name\": \"\xED\xA0\x80")), Contains("object.name"));
  CHECK_THAT(ErrorOf(Edited("\"name\": \"", "\"name\": \"\\udc00")), Contains("object.name"));
  CHECK_THAT(ErrorOf(Edited("\"name\": \"", "\"name\": \"\xF4\x90\x80\x80")), Contains("object.name"));
  // Well-formed UTF-8 is a name like any other.
  CHECK(ErrorOf(Edited("\"name\": \"", "\"name\": \"Dose \xC3\xA9 \xE2\x82\xAC ")).empty());
}

TEST_CASE("plan reader: nesting and counts are refused before the document grows", "[plan_file]") {
  // 50 MB of '[' took 3.7 GB as a document; refused at the ninth level.
  const std::string deep(50u << 20, '[');
  CHECK_THAT(ErrorOf(deep), Contains("nested deeper than 8 levels"));
  // One element past the longest array.
  std::string list;
  for (std::size_t i = 0; i <= limits::kMaxWaypoints; ++i) list += "0,";
  const std::string many = Edited("\"waypoints\": [", "\"waypoints\": [" + list);
  CHECK_THAT(ErrorOf(many), Contains("waypoints[50000]: more than 50000 elements in one array"));
  // Too many vertices: an array the document may hold but a polygon may not.
  std::string vertices;
  for (std::size_t i = 0; i <= limits::kMaxVertices; ++i) vertices += "[0, 0],";
  CHECK_THAT(ErrorOf(Edited("\"polygon\": [", "\"polygon\": [" + vertices)), Contains("object.polygon: more than 10000 vertices"));
  CHECK_THAT(ErrorOf(std::string(limits::kMaxPlanBytes + 1, ' ')), Contains("larger than 64 MiB"));
}

TEST_CASE("plan reader: seeds run from 0 to 2^64 - 1, and what is written is read", "[plan_file]") {
  Plan plan = ParsePlanJson(FixtureText(), "p.json");
  for (const std::uint64_t seed : {std::uint64_t{0}, std::uint64_t{1} << 63, (std::uint64_t{1} << 63) + 1,
                                   std::numeric_limits<std::uint64_t>::max()}) {
    plan.seed = seed;
    const std::string text = PlanToJson(plan);
    CHECK(ParsePlanJson(text, "p.json").seed == seed);
    CHECK(PlanToJson(ParsePlanJson(text, "p.json")) == text);
  }
  CHECK_THAT(ErrorOf(Edited("\"seed\": 2", "\"seed\": -1")), Contains("seed: must be >= 0"));
  CHECK_THAT(ErrorOf(Edited("\"seed\": 2", "\"seed\": 18446744073709551616")), Contains("seed: expected an integer"));
  CHECK_THAT(ErrorOf(Edited("\"seed\": 2", "\"seed\": 2.5")), Contains("seed: expected an integer"));
}

TEST_CASE("plan reader: file text in messages is escaped", "[plan_file]") {
  const std::string message = ErrorOf(Edited("\"task\": \"pick\"", "\"task\": \"\\u001b]0;owned\\u0007\\u009b2J\""));
  CHECK_THAT(message, Contains("task: unexpected value '\\x1B]0;owned\\x07\\xC2\\x9B2J'"));
  const std::string reason = "\\u001b[2J\\r\\u0000 done";
  Plan plan = ParsePlanJson(Edited("\"reason\": \"\"", "\"reason\": \"" + reason + "\""), "p.json");
  plan.status = PlanStatus::kInfeasible;
  const VerifyReport report = VerifyPlan(plan);
  CHECK_THAT(report.violation, Contains("'infeasible': \\x1B[2J\\r\\x00 done"));
}

TEST_CASE("PrintableText: controls and invalid UTF-8 as \\xNN, other text kept", "[plan_file]") {
  CHECK(PrintableText("plain ascii") == "plain ascii");
  CHECK(PrintableText("a\nb\tc\\") == "a\\nb\\tc\\\\");
  CHECK(PrintableText("\x1b[31mred\x7f") == "\\x1B[31mred\\x7F");
  CHECK(PrintableText("\xC3\xA9\xE2\x82\xAC\xF0\x9F\x98\x80") == "\xC3\xA9\xE2\x82\xAC\xF0\x9F\x98\x80");
  CHECK(PrintableText("\xC2\x9B") == "\\xC2\\x9B");        // C1 CSI
  CHECK(PrintableText("\xC0\xAF") == "\\xC0\\xAF");        // overlong '/'
  CHECK(PrintableText("\xE2\x82") == "\\xE2\\x82");        // cut short
  CHECK(PrintableText("\xED\xA0\x80") == "\\xED\\xA0\\x80");  // surrogate
  CHECK(IsValidUtf8("\xC3\xA9"));
  CHECK_FALSE(IsValidUtf8("\xC3"));
  CHECK_FALSE(IsValidUtf8("\xF5\x80\x80\x80"));
}

}  // namespace
}  // namespace tippick
