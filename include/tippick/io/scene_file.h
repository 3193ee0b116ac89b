#pragma once
/// Scene files (YAML, docs/spec/object-format.md, "Scene file format").

#include <string>

#include "tippick/planning/problem.h"
#include "tippick/planning/scene.h"

namespace tippick {

/// Parses a scene document strictly: unknown keys rejected, numbers finite, every
/// obstacle polygon valid (the Polygon rules) and named uniquely. Throws
/// InputError(kInvalidData) naming `name`, the line and the field.
Scene ParseSceneYaml(const std::string& text, const std::string& name);

/// Reads a scene file (kUnreadable when missing or unreadable, kInvalidData otherwise).
Scene ReadSceneFile(const std::string& path);

/// Checks the problem's start against its scene, as the planners do first: the object
/// resting on its start edge at start_x must not overlap an obstacle. Throws
/// InputError(kInvalidData) "SCENE_PATH: obstacles: obstacle 'NAME' overlaps the
/// object's start pose", so the file is named before any planning.
void CheckSceneStart(const PlanningProblem& problem, const std::string& scene_path);

}  // namespace tippick
