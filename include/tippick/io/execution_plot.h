#pragma once
/// The paper's Fig. 7 for one execution: motor angles (set point and measured) and
/// torques (measured and predicted, with the limit) over time, each state shaded.

#include <string>

#include "tippick/hardware/execution.h"

namespace tippick {

/// The SVG document (deterministic for a given record; `title` escaped).
std::string ExecutionPlotSvg(const ExecutionRecord& record, const std::string& title);

/// The log as CSV: one row per sample (time_s, state, step, the set points, measured
/// angles, speeds and torques, predicted torques, clamped), fixed decimals.
std::string ExecutionLogCsv(const ExecutionRecord& record);

}  // namespace tippick
