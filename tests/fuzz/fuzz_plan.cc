// libFuzzer harness for the plan reader and the verifier: any input must either be
// refused with tippick::InputError (a printable message) or parse into a plan that
// VerifyPlan checks without throwing, that writes back to the same document, and that
// renders (verified or not) to an SVG without NaN or infinite numbers; a crash, hang,
// leak, other exception or a verdict without a reason is a bug.

#include <cctype>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "tippick/errors.h"
#include "tippick/io/plan_file.h"
#include "tippick/io/svg_render.h"
#include "tippick/planning/printable.h"
#include "tippick/planning/verify.h"

namespace {

// "nan" or "inf" standing alone, as printf writes a NaN or infinite number; words
// such as "infeasible" (the plan's status in the title) have letters around them.
bool HasNonFiniteNumber(const std::string& svg) {
  const auto letter = [](char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0; };
  for (const char* word : {"nan", "inf"}) {
    for (std::size_t at = svg.find(word); at != std::string::npos; at = svg.find(word, at + 1)) {
      const bool before = at > 0 && letter(svg[at - 1]);
      const bool after = at + 3 < svg.size() && letter(svg[at + 3]);
      if (!before && !after) return true;
    }
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  tippick::Plan plan;
  try {
    plan = tippick::ParsePlanJson(text, "fuzz.json");
  } catch (const tippick::InputError& e) {
    // Messages are printable: file text in them is escaped.
    if (!tippick::IsValidUtf8(e.what())) std::abort();
    return 0;
  }
  const tippick::VerifyReport report = tippick::VerifyPlan(plan);
  if (!report.valid && report.violation.empty()) std::abort();
  if (!tippick::IsValidUtf8(report.violation)) std::abort();
  // What parses is written back and read again to the same document.
  const std::string again = tippick::PlanToJson(plan);
  if (tippick::PlanToJson(tippick::ParsePlanJson(again, "again.json")) != again) std::abort();
  // `tippick render` draws any plan that reads, with finite numbers. The file's text
  // is dropped so that a lone "nan" or "inf" in the SVG can only be a number.
  plan.object_name = plan.reason = plan.planner = "";
  for (const std::string& svg : {tippick::RenderStoryboardSvg(plan), tippick::RenderAnimatedSvg(plan)}) {
    if (HasNonFiniteNumber(svg)) std::abort();
  }
  return 0;
}
