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

/// Parses a plan document strictly, in bounded memory: at most limits::kMaxPlanBytes
/// of text without NUL bytes, nesting, value and array counts refused before the
/// document grows past them (tippick/planning/limits.h), no duplicate keys, UTF-8
/// strings, every required field present with the right type, no unknown fields,
/// every number finite and in its physical range (limits::kMass, ...), a seed any
/// integer from 0 to 2^64 - 1. Throws InputError(kInvalidData) naming the field by
/// its JSON path ("FILE: waypoints[3].t: ..."), file text in it escaped (PrintableText).
/// Checks no relation between fields: that is VerifyPlan's.
Plan ParsePlanJson(const std::string& text, const std::string& name);

/// Reads a plan file (kUnreadable when missing; kInvalidData when larger than
/// limits::kMaxPlanBytes, refused by its size before it is read).
Plan ReadPlanFile(const std::string& path);

}  // namespace tippick
