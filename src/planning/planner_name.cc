#include <algorithm>

#include "tippick/planning/ompl_planner.h"

namespace tippick {

namespace {
constexpr const char* kAnalytic = "analytic";
constexpr const char* kOmplPrefix = "ompl:";
}  // namespace

std::string PlannerName::ToString() const { return analytic() ? kAnalytic : kOmplPrefix + ompl; }

std::optional<PlannerName> ParsePlannerName(const std::string& text) {
  if (text == kAnalytic) return PlannerName{};
  const std::string prefix = kOmplPrefix;
  if (text.compare(0, prefix.size(), prefix) != 0) return std::nullopt;
  const std::string name = text.substr(prefix.size());
  const std::vector<std::string>& names = OmplPlannerNames();
  if (std::find(names.begin(), names.end(), name) == names.end()) return std::nullopt;
  return PlannerName{name};
}

}  // namespace tippick
