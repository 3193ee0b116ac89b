#pragma once
/// SVG figures of a plan: a storyboard of panels, or one animated panel.
///
/// Both renderers are pure: the same plan and options give byte-identical text. Every
/// panel of one rendering shares one world scale (fitted to all waypoints, fingers
/// included), with the world's y axis pointing up on the page.
///
/// A plan that is not solved, or has no waypoints, renders as a single static panel:
/// the object at its first waypoint pose (or, without waypoints, its body frame lowered
/// onto the ground) with the status and reason written under it. This is a figure of
/// the failure, not an error.

#include <string>
#include <vector>

#include "tippick/planning/plan.h"

namespace tippick {

/// What to draw and how large.
struct RenderOptions {
  int frames = 10;                 ///< storyboard panels (first, last and step starts always in)
  int columns = 0;                 ///< storyboard columns; 0 picks at most 5 per row
  double panel_px = 300.0;         ///< largest panel drawing extent, px
  int max_animation_frames = 200;  ///< animated SVG keeps at most this many waypoints
  double hold_s = 1.0;             ///< animated SVG shows the last frame this long before looping
  bool cones = true;               ///< draw each contact's friction cone
};

/// Indices of the waypoints to draw, ascending: the first and last waypoint, the first
/// waypoint of every step, then evenly spaced ones up to `count` (fewer when the plan has
/// fewer waypoints; when step starts alone exceed `count`, an even subset of them).
std::vector<int> SelectFrames(const Plan& plan, int count);

/// Grid of panels, one per SelectFrames(plan, options.frames) waypoint.
std::string RenderStoryboardSvg(const Plan& plan, const RenderOptions& options = {});

/// One looping panel (SMIL discrete visibility keyed to waypoint times) over
/// SelectFrames(plan, options.max_animation_frames). Without animation support the
/// first frame shows.
std::string RenderAnimatedSvg(const Plan& plan, const RenderOptions& options = {});

/// Writes text to a file atomically (WriteFileAtomically); throws
/// InputError(kUnreadable) when it cannot.
void WriteSvgFile(const std::string& svg, const std::string& path);

}  // namespace tippick
