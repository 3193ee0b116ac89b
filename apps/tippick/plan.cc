// `tippick plan`: plan a pick or a place and write the plan file.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "commands.h"
#include "tippick/errors.h"
#include "tippick/io/arm_file.h"
#include "tippick/io/input_limits.h"
#include "tippick/io/object_file.h"
#include "tippick/io/plan_file.h"
#include "tippick/io/scene_file.h"
#include "tippick/io/svg_render.h"
#include "tippick/mechanics/antipodal.h"
#include "tippick/planning/analytic_planner.h"
#include "tippick/planning/limits.h"
#include "tippick/planning/ompl_planner.h"
#include "tippick/trajectory/joint_torque.h"
#include "tippick/trajectory/trajectory.h"

namespace tippick::cli {
namespace {

// A default value as --help shows it (%g).
std::string Shown(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

struct PlanOptions {
  std::string object_path;
  std::optional<double> delta;
  std::optional<double> mu_ground;
  std::optional<std::string> surface;
  std::optional<double> mu_finger;
  double finger_radius = defaults::kFingerRadius;
  std::optional<double> max_grip_force;
  double tip_clearance = AnalyticPlannerOptions{}.tip_clearance;
  double lift_height = AnalyticPlannerOptions{}.lift_height;
  double hold_stiffness = GripperSpec{}.hold_stiffness;
  std::optional<int> rest_edge;
  std::string planner = "analytic";
  double time_limit = 10.0;
  std::optional<std::uint64_t> seed;
  std::string output;
  std::string svg;
  std::optional<std::string> scene;
  std::optional<std::string> arm;
  bool place = false;
  bool allow_squeeze = false;
  bool json = false;
  bool list_planners = false;
  bool verbose = false;
};

// What the plan file will hold must be what its readers take (limits.h): refused
// here, before planning, rather than written and then refused by every reader.
// `mu_ground_from`, `mu_finger_from`: where each coefficient came from (a flag or the
// object file's field), for the message.
void CheckFileLimits(const PlanningProblem& p, const std::string& object_path, const std::string& mu_ground_from,
                     const std::string& mu_finger_from) {
  const auto check = [](double v, const limits::Range& r, const std::string& what) {
    if (!r.Contains(v)) {
      char range[192];
      std::snprintf(range, sizeof range, " %g is outside [%g, %g]%s%s (%s)", v, r.lo, r.hi, *r.unit ? " " : "", r.unit,
                    r.why);
      ThrowInvalidData(what + range + ": a plan file cannot hold it");
    }
  };
  check(p.gripper.delta, limits::kDelta, "--delta");
  check(p.gripper.finger_radius, limits::kFingerRadius, "--finger-radius");
  check(p.mu_ground, limits::kFriction, mu_ground_from);
  check(p.mu_finger, limits::kFriction, mu_finger_from);
  check(p.object.mass, limits::kMass, object_path + ": mass");
  for (const Vec2& v : p.object.polygon.vertices()) {
    check(v.x(), limits::kCoordinate, object_path + ": polygon x");
    check(v.y(), limits::kCoordinate, object_path + ": polygon y");
  }
  if (p.object.polygon.vertices().size() > limits::kMaxVertices) {
    ThrowInvalidData(object_path + ": more than " + std::to_string(limits::kMaxVertices) + " vertices for a plan file");
  }
}

// Refuses a solved plan the arm cannot execute (out of its reach or joint limits, or
// needing more than its motors' torque at some waypoint): the plan becomes infeasible
// with the reason. Otherwise the peak |torque| of each motor over the waypoints, N m.
std::optional<Vec2> CheckOnArm(Plan& plan, const DdArm& arm, bool analytic) {
  std::string why;
  const PlanTrajectory timed = TimePlan(plan, EndEffectorLimits{}, arm);
  if (!timed.ok) {
    // The paper's procedure assumes an arm that takes any finger pose; say why this
    // arm cannot execute it (the OMPL planners plan within the arm's reach).
    why = "the " + std::string(analytic ? "analytic " : "") + "plan is not one the arm can execute: " + timed.reason;
    if (analytic) why += "; the OMPL planners plan within the arm's reach and joint limits (--planner ompl:RRT)";
  } else if (const std::optional<TorqueExcess> excess = FindTorqueExcess(plan, timed.arm, timed.waypoint_torques)) {
    why = "the arm's motors cannot hold the plan: " + excess->reason;
  } else {
    return PeakTorques(timed.waypoint_torques);
  }
  plan.status = PlanStatus::kInfeasible;
  plan.reason = why;
  plan.steps.clear();
  plan.waypoints.clear();
  return std::nullopt;
}

int RunPlan(const PlanOptions& o) {
  if (o.list_planners) {
    std::cout << PlannerName{}.ToString() << '\n';
    for (const std::string& name : OmplPlannerNames()) std::cout << PlannerName{name}.ToString() << '\n';
    return kExitOk;
  }
  if (o.object_path.empty()) throw CLI::RequiredError("OBJECT");
  RefuseOutputOverInput({{"-o", o.output}, {"--svg", o.svg}},
                        {{"OBJECT", o.object_path}, {"--scene", o.scene.value_or("")}, {"--arm", o.arm.value_or("")}});
  const std::optional<PlannerName> planner = ParsePlannerName(o.planner);
  if (!planner) throw CLI::ValidationError("--planner", "unknown planner '" + o.planner + "' (see --list-planners)");
  const bool analytic = planner->analytic();
  const std::string& ompl_name = planner->ompl;
  if (!(std::isfinite(o.time_limit) && o.time_limit > 0.0 && o.time_limit <= input_limits::kMaxPlanTime)) {
    throw CLI::ValidationError("--time", "must be a number of seconds in (0, " + Shown(input_limits::kMaxPlanTime) +
                                             "], got " + Shown(o.time_limit));
  }
  if (!o.delta) throw CLI::RequiredError("--delta");
  if (!(std::isfinite(*o.delta) && *o.delta > 0.0)) ThrowInvalidData("--delta must be a finite distance > 0 m");
  if (!(std::isfinite(o.finger_radius) && o.finger_radius >= 0.0)) {
    ThrowInvalidData("--finger-radius must be a finite distance >= 0 m");
  }
  CheckCoefficient(o.mu_ground, "--mu-ground");
  CheckCoefficient(o.mu_finger, "--mu-finger");
  if (o.max_grip_force && !(*o.max_grip_force > 0.0)) ThrowInvalidData("--max-grip-force must be a force > 0 N");
  if (!(std::isfinite(o.tip_clearance) && o.tip_clearance >= 0.0 && o.tip_clearance <= 0.005)) {
    ThrowInvalidData("--tip-clearance must be a distance from 0 to 0.005 m");
  }
  if (!(std::isfinite(o.lift_height) && o.lift_height >= 0.005 && o.lift_height <= 1.0)) {
    ThrowInvalidData("--lift-height must be a height from 0.005 to 1 m");
  }
  if (!(o.hold_stiffness > 0.0)) ThrowInvalidData("--hold-stiffness must be a stiffness > 0 N m/rad (inf: rigid)");
  if (o.rest_edge && *o.rest_edge < 0) {
    ThrowInvalidData("--rest-edge must be an edge index >= 0 (see inspect), got " + std::to_string(*o.rest_edge));
  }
  const SurfaceTable surfaces = BundledSurfaces();
  const ObjectModel object = ReadObjectFile(o.object_path, surfaces);
  RefuseOutputOverInput({{"-o", o.output}, {"--svg", o.svg}}, {{"OBJECT's mesh", object.mesh_file}});

  PlanningProblem problem{object, GripperSpec{*o.delta, o.finger_radius}};
  if (o.max_grip_force) problem.gripper.max_grip_force = *o.max_grip_force;
  problem.gripper.hold_stiffness = o.hold_stiffness;
  problem.mu_finger = o.mu_finger.value_or(object.mu_finger.value_or(kDefaultFingerFriction));
  if (o.mu_ground) {
    problem.mu_ground = *o.mu_ground;
  } else if (o.surface) {
    problem.mu_ground = SurfaceFriction(surfaces, *o.surface);
  } else {
    problem.mu_ground = object.mu_ground.value_or(kDefaultGroundFriction);
  }
  problem.rest_edge = o.rest_edge.value_or(object.rest_edge.value_or(-1));
  problem.task = o.place ? Task::kPlace : Task::kPick;
  const std::string from_file = o.object_path + ": friction.";
  CheckFileLimits(problem, o.object_path,
                  o.mu_ground ? "--mu-ground" : o.surface ? "--surface " + *o.surface : from_file + "ground",
                  o.mu_finger ? "--mu-finger" : from_file + "finger");
  if (problem.rest_edge >= 0) {
    const std::vector<RestingEdge> resting = StableRestingEdges(object.polygon, object.com);
    std::string stable;
    for (const RestingEdge& r : resting) stable += (stable.empty() ? "" : ", ") + std::to_string(r.index);
    if (std::none_of(resting.begin(), resting.end(), [&](const RestingEdge& r) { return r.index == problem.rest_edge; })) {
      ThrowInvalidData((o.rest_edge ? std::string("--rest-edge: ") : o.object_path + ": rest_edge: ") + "edge " +
                       std::to_string(problem.rest_edge) + " is not a stable resting edge of " + o.object_path +
                       " (stable: " + (stable.empty() ? std::string("none") : stable) + ")");
    }
  }
  if (o.scene) {
    problem.scene = ReadSceneFile(*o.scene);
    CheckSceneStart(problem, *o.scene);
  }
  if (o.arm) problem.arm = ReadArmFile(*o.arm);

  AnalyticPlanInfo info;
  Plan plan;
  if (analytic) {
    AnalyticPlannerOptions options;
    options.tip_clearance = o.tip_clearance;
    options.lift_height = o.lift_height;
    options.allow_squeeze = o.allow_squeeze;
    plan = PlanAnalytic(problem, options, &info);
    // The paper's model needs antipodal pairs too: no hint where there are none.
    if (plan.status == PlanStatus::kInfeasible && !o.allow_squeeze &&
        !FindAntipodalPairs(problem.object.polygon, problem.gripper.delta, problem.mu_finger).empty()) {
      plan.reason += " (squeeze-free plans only; --allow-squeeze also tries the paper's model)";
    }
    plan.seed = o.seed.value_or(0);
  } else {
    OmplPlannerOptions options;
    options.planner = ompl_name;
    options.time_limit = o.time_limit;
    options.seed = o.seed.value_or(1);
    options.model.tip_clearance = o.tip_clearance;
    SeedOmplOnce(options.seed);  // before OMPL makes its first generator
    SetOmplConsole(o.verbose);
    plan = PlanOmpl(problem, options);
  }
  std::optional<Vec2> peak_torque;
  if (problem.arm && plan.status == PlanStatus::kSolved) peak_torque = CheckOnArm(plan, *problem.arm, analytic);
  if (!o.output.empty()) WritePlanFile(plan, o.output);
  if (!o.svg.empty()) WriteSvgFile(RenderStoryboardSvg(plan), o.svg);

  int steps = 0, regrasps = 0;
  for (const PlanStep& s : plan.steps) {
    ++steps;
    regrasps += s.kind == StepKind::kRegrasp;
  }
  if (o.json) {
    nlohmann::ordered_json summary{{"status", ToString(plan.status)},         {"reason", plan.reason},
                                   {"planner", plan.planner},       {"seed", plan.seed},
                                   {"planning_time_s", plan.planning_time_s},
                                   {"steps", steps},                {"waypoints", plan.waypoints.size()}};
    if (peak_torque) summary["peak_torque_nm"] = {(*peak_torque)[0], (*peak_torque)[1]};
    std::cout << summary.dump() << '\n';
  } else if (plan.status == PlanStatus::kSolved) {
    std::cout << ToString(problem.task) << " of " << object.name << ": solved, " << steps << " steps (" << regrasps
              << " regrasps), " << plan.waypoints.size() << " waypoints, verified"
              << (info.squeeze_free ? "" : "; NOTE: relies on the fingers squeezing (the paper's model)");
    if (peak_torque) {
      std::cout << "; peak joint torques " << Fixed((*peak_torque)[0], 3) << ", " << Fixed((*peak_torque)[1], 3)
                << " N m (limit " << Shown(problem.arm->motors.torque_limit) << ")";
    }
    if (!o.output.empty()) std::cout << "; written to " << o.output;
    std::cout << '\n';
  } else {
    std::cout << ToString(problem.task) << " of " << object.name << ": " << ToString(plan.status) << ": " << plan.reason << '\n';
  }
  return plan.status == PlanStatus::kSolved ? kExitOk : kExitNo;
}

}  // namespace

void CheckCoefficient(const std::optional<double>& mu, const char* flag) {
  if (mu && !(std::isfinite(*mu) && *mu >= 0.0)) {
    ThrowInvalidData(std::string(flag) + " must be a finite coefficient >= 0");
  }
}

double SurfaceFriction(const SurfaceTable& surfaces, const std::string& name) {
  const auto it = surfaces.find(name);
  if (it == surfaces.end()) ThrowInvalidData("--surface: unknown surface '" + name + "'");
  return it->second;
}

void RegisterPlan(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* c = app.add_subcommand("plan", "Plan a pick (default) or a place of an object");
  c->add_option("OBJECT", o->object_path, "object file (YAML)")->check(FileName());
  c->add_option("--delta", o->delta, "finger distance, m");
  c->add_option("--mu-ground", o->mu_ground, "object-ground friction coefficient");
  c->add_option("--surface", o->surface, "ground surface name from data/surfaces.yaml");
  c->add_option("--mu-finger", o->mu_finger, "object-finger friction coefficient");
  c->add_option("--finger-radius", o->finger_radius, "finger radius, m (default " + Shown(defaults::kFingerRadius) + ")");
  c->add_option("--max-grip-force", o->max_grip_force,
                "lift only where the fingers need at most this total normal force to hold the object, N "
                "(default: no bound)");
  c->add_option("--tip-clearance", o->tip_clearance,
                "while tipping, the finger the object does not need stands this far off "
                "its face, m (default 0.0002; 0: both fingers on the object)");
  c->add_flag("--allow-squeeze", o->allow_squeeze,
              "analytic planner: where no squeeze-free plan exists, fall back to the paper's model, whose "
              "plans may hold only while the fingers squeeze the object (docs/planner.md)");
  c->add_option("--lift-height", o->lift_height,
                "analytic planner: the lift ends with the object's lowest point this high, m (default 0.020)");
  c->add_option("--hold-stiffness", o->hold_stiffness,
                "how stiffly gripper and arm resist the held object's turn, N m/rad: the lift also clears "
                "the ground with the object turned by gravity's moment over this (default 2; inf: rigid)");
  c->add_option("--rest-edge", o->rest_edge, "resting edge at the start (see inspect)");
  c->add_option("--planner", o->planner, "planner name (see --list-planners)");
  c->add_option("--time", o->time_limit, "planning time limit of an OMPL planner, s (default 10; the search stops at its first plan)");
  c->add_option("--seed", o->seed, "random seed of an OMPL planner (default 1); recorded for the deterministic analytic planner (default 0)")
      ->transform(SeedValidator());
  c->add_option("-o,--output", o->output, "plan file to write (JSON)")->check(FileName());
  c->add_option("--svg", o->svg, "also write the plan's storyboard (SVG)")->check(FileName());
  c->add_option("--scene", o->scene, "scene file: obstacles and the start x (YAML)")->check(FileName());
  c->add_option("--arm", o->arm, "arm file: plan within its reach and joint limits (YAML; OMPL planners)")->check(FileName());
  c->add_flag("--place", o->place, "plan a place instead of a pick");
  c->add_flag("--json", o->json, "print the summary as JSON");
  c->add_flag("--list-planners", o->list_planners, "print the accepted planner names and exit");
  c->add_flag("--verbose", o->verbose, "let OMPL print its progress messages (on stderr)");
  c->callback([o, &exit_code] { exit_code = RunPlan(*o); });
}

}  // namespace tippick::cli
