// `tippick verify`: re-check a plan file on its own.

#include <iostream>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "tippick/errors.h"
#include "tippick/io/plan_file.h"
#include "tippick/planning/verify.h"

namespace tippick::cli {

Plan ReadPlanForReplay(const std::string& path, bool unverified, std::ostream& note) {
  Plan plan = ReadPlanFile(path);
  if (plan.status != PlanStatus::kSolved) return plan;  // the caller says there is nothing to replay
  const VerifyReport report = VerifyPlan(plan);
  if (report.valid) return plan;
  const bool malformed = report.rule == "plan" || report.rule == "steps";
  if (!unverified || malformed) {
    ThrowInvalidData(path + ": not a verified plan: " + report.violation +
                     (malformed ? "" : " (--unverified replays it anyway)"));
  }
  note << path << ": unverified: " << report.violation << "; used anyway (--unverified)\n";
  return plan;
}

CLI::Validator SeedValidator() {
  // CLI11 reads the text with strtoull, base 0: "-1" wraps, "010" is octal and a
  // number past 2^64 - 1 saturates. Only decimal digits pass, leading zeros dropped.
  return CLI::Validator(
      [](std::string& text) -> std::string {
        const std::string max = "18446744073709551615";
        const std::string why = "must be an integer from 0 to " + max;
        if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos) return why;
        const std::size_t nonzero = text.find_first_not_of('0');
        text = nonzero == std::string::npos ? "0" : text.substr(nonzero);
        if (text.size() > max.size() || (text.size() == max.size() && text > max)) return why;
        return "";
      },
      "SEED");
}

CLI::Validator FileName() {
  return CLI::Validator([](const std::string& text) { return text.empty() ? "needs a file name, got ''" : ""; },
                        "FILE");
}

void RegisterVerify(CLI::App& app, int& exit_code) {
  auto path = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  CLI::App* c = app.add_subcommand("verify", "Re-check every waypoint of a plan file");
  c->add_option("PLAN", *path, "plan file (JSON)")->required()->check(FileName());
  c->add_flag("--json", *json, "print the report as JSON");
  c->callback([path, json, &exit_code] {
    const VerifyReport report = VerifyPlan(ReadPlanFile(*path));
    if (*json) {
      nlohmann::ordered_json out{{"valid", report.valid}, {"waypoints", report.waypoints},
                                 {"violation", report.violation}};
      std::cout << out.dump() << '\n';
    } else if (report.valid) {
      std::cout << *path << ": valid, " << report.waypoints << " waypoints\n";
    } else {
      std::cout << *path << ": invalid: " << report.violation << '\n';
    }
    exit_code = report.valid ? kExitOk : kExitNo;
  });
}

}  // namespace tippick::cli
