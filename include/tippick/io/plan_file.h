#pragma once
/// Plan files: strict JSON, docs/spec/plan-format.md.

#include <string>

#include "tippick/planning/plan.h"

namespace tippick {

/// The plan as one JSON document (2-space indent, keys in the spec's order, doubles
/// printed to round-trip exactly), ending in a newline.
std::string PlanToJson(const Plan& plan);

/// Writes PlanToJson to a file atomically (WriteFileAtomically); throws
/// InputError(kUnreadable) when it cannot.
void WritePlanFile(const Plan& plan, const std::string& path);

/// Parses a plan document strictly: every required field present with the right type,
/// no unknown fields, finite numbers. Throws InputError(kInvalidData) naming the field.
Plan ParsePlanJson(const std::string& text, const std::string& name);

/// Reads a plan file (kUnreadable when missing).
Plan ReadPlanFile(const std::string& path);

}  // namespace tippick
