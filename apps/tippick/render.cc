// `tippick render`: draw a plan file as an SVG storyboard or animation.

#include <memory>
#include <string>

#include "commands.h"
#include "tippick/io/plan_file.h"
#include "tippick/io/svg_render.h"
#include "tippick/planning/printable.h"

namespace tippick::cli {

void RegisterRender(CLI::App& app, int& exit_code) {
  auto path = std::make_shared<std::string>();
  auto output = std::make_shared<std::string>();
  auto animate = std::make_shared<bool>(false);
  auto frames = std::make_shared<int>(0);
  CLI::App* c = app.add_subcommand("render", "Draw a plan as an SVG storyboard or animation");
  c->footer("A plan that is not solved is drawn as one panel with its reason (exit 0).");
  c->add_option("PLAN", *path, "plan file (JSON)")->required()->check(FileName());
  c->add_option("-o,--output", *output, "SVG file to write")->required()->check(FileName());
  c->add_flag("--animate", *animate, "one looping animated panel instead of a storyboard");
  c->add_option("--frames", *frames,
                "storyboard panels (default 10), or with --animate the most waypoints "
                "animated (default 200)")
      ->check(CLI::Range(2, 2000));
  c->callback([path, output, animate, frames, &exit_code] {
    RefuseOutputOverInput({{"-o", *output}}, {{"PLAN", *path}});
    Plan plan = ReadPlanFile(*path);
    // File text drawn as text: no control characters (not even escaped, XML 1.0 has
    // none) and no invalid UTF-8.
    plan.reason = PrintableText(plan.reason);
    plan.object_name = PrintableText(plan.object_name);
    plan.planner = PrintableText(plan.planner);
    RenderOptions options;
    if (*frames > 0) (*animate ? options.max_animation_frames : options.frames) = *frames;
    const std::string svg =
        *animate ? RenderAnimatedSvg(plan, options) : RenderStoryboardSvg(plan, options);
    WriteSvgFile(svg, *output);
    exit_code = kExitOk;
  });
}

}  // namespace tippick::cli
