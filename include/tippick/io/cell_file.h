#pragma once
/// Cell files (YAML, docs/cell-format.md): where the plan's plane sits in a robot's
/// base frame and where the robot's tool frame sits on the plan's end-effector.

#include <string>

#include "tippick/trajectory/robot_frame.h"

namespace tippick {

/// Parses a cell document strictly: unknown keys rejected, numbers finite, points
/// within input_limits::kMaxCellCoordinate, each frame's three axes unit and
/// orthogonal within input_limits::kCellAxisTolerance and right-handed (x cross y = z).
/// The rotations kept are the nearest exact ones. Throws InputError(kInvalidData)
/// naming `name` and the field.
RobotCell ParseCellYaml(const std::string& text, const std::string& name);

/// Reads a cell file (kUnreadable when missing or unreadable).
RobotCell ReadCellFile(const std::string& path);

}  // namespace tippick
