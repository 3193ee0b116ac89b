// One timing law: the trajectory file of a plan, replayed, does what the plan's replay
// does. The plan's replay drives the finger centres linearly between the waypoints at
// their times; the file is a second path to the same motion: the C1 cubic of `tippick
// trajectory` through the same waypoints at the same times, sampled, written to CSV,
// parsed back and replayed by SimulateTrajectory.

#include <cmath>
#include <string>

#include <catch2/catch.hpp>

#include "simulation/simulation_test_util.h"
#include "tippick/errors.h"
#include "tippick/io/plan_file.h"
#include "tippick/simulation/physics.h"
#include "tippick/trajectory/trajectory.h"

namespace tippick {
namespace {

using test::BundledPlan;

Plan Fixture(const std::string& name) { return ReadPlanFile(std::string(TIPPICK_TEST_DATA_DIR) + "/plans/" + name); }

// The plan's trajectory file without an arm (the plan's own times), read back.
TrajectorySamples FileOf(const Plan& plan, double rate_hz) {
  const PlanTrajectory timed = TimePlan(plan, EndEffectorLimits{}, std::nullopt);
  REQUIRE(timed.ok);
  REQUIRE(timed.stretch.stretched == 0);
  return ParseTrajectoryCsv(TrajectoryCsv(timed, rate_hz), "trajectory.csv");
}

void RequireSameOutcome(const std::string& name, const Plan& plan, ReplayGuards guards, double rate_hz) {
  SimulationSettings settings;
  settings.guards = guards;
  const SimulationResult own = SimulatePlan(plan, settings);
  const SimulationResult file = SimulateTrajectory(plan, FileOf(plan, rate_hz), settings);
  const double moved = (file.final_pose.head<2>() - own.final_pose.head<2>()).norm();
  const double turned = std::abs(file.final_pose.z() - own.final_pose.z());
  INFO(name << " (" << ReplayGuardsName(guards) << ", " << rate_hz << " Hz): plan "
            << (own.success ? "success" : own.message) << " at " << own.failure_time << " s; file "
            << (file.success ? "success" : file.message) << " at " << file.failure_time << " s; final poses "
            << moved * 1e3 << " mm, " << turned << " rad apart");
  CHECK(file.success == own.success);
  CHECK(file.reason == own.reason);
  // The cubic and the straight lines through the same waypoints at the same times part
  // between waypoints where the speed changes (a contact change's slow interval), and
  // the samples' chords add a h^2 / 8; the compliant mount and the contacts carry that
  // into the final pose. Measured here: up to 0.43 mm and 2.0 mrad (the water bottle's
  // cantilevered lift, which sags on the mount; the carton's place, 0.35 mm along the
  // ground). Bound: 1 mm, a third of the 3 mm slip and slide thresholds that decide an
  // outcome, and 5 mrad. A failure is the same failure within 0.1 s (measured: 6 ms).
  if (own.success) {
    CHECK(moved < 1e-3);
    CHECK(turned < 5e-3);
  } else {
    CHECK(std::abs(file.failure_time - own.failure_time) < 0.1);
  }
}

TEST_CASE("a plan's trajectory file replays as the plan does: analytic and OMPL, pick and place, open loop and guarded",
          "[simulation][trajectory_replay]") {
  struct Case {
    std::string name;
    Plan plan;
  };
  const Case cases[] = {
      {"analytic cylinder rubber pick", BundledPlan("cylinder", 0.0505, "rubber")},
      {"analytic water bottle carpet pick", BundledPlan("water_bottle", 0.0405, "carpet")},
      {"analytic potato chip carton rubber place", BundledPlan("potato_chip_carton", 0.0605, "rubber", Task::kPlace)},
      // Fails open loop (the lift starts on one finger), succeeds guarded: both files do the same.
      {"ompl:KPIECE1 container masking tape pick", Fixture("beverage_container_masking_tape_pick_lift.json")},
      {"ompl place potato chip carton mdf", Fixture("potato_chip_carton_mdf_place_swing.json")},
  };
  for (const Case& c : cases) {
    for (const ReplayGuards guards : {ReplayGuards::kOpenLoop, ReplayGuards::kGuarded})
      RequireSameOutcome(c.name, c.plan, guards, 1000.0);
  }
  // The default rate, 100 Hz: 5 samples over a 0.05 s contact change.
  RequireSameOutcome(cases[0].name, cases[0].plan, ReplayGuards::kOpenLoop, 100.0);
  RequireSameOutcome(cases[3].name, cases[3].plan, ReplayGuards::kOpenLoop, 100.0);
}

TEST_CASE("a trajectory that is not the plan's is refused", "[simulation][trajectory_replay]") {
  const Plan plan = BundledPlan("cylinder", 0.0505, "rubber");
  TrajectorySamples samples = FileOf(plan, 100.0);
  TrajectorySamples longer = samples;
  longer.plan_time.back() += 1.0;  // runs past the plan's end
  CHECK_THROWS_WITH(SimulateTrajectory(plan, longer), Catch::Contains("not a trajectory of this plan"));
  TrajectorySamples elsewhere = samples;
  for (auto& f : elsewhere.fingers) f[0].x() += 0.003;  // starts 3 mm off the plan's fingers
  CHECK_THROWS_WITH(SimulateTrajectory(plan, elsewhere), Catch::Contains("not a trajectory of this plan"));
  // Another plan's trajectory (the water bottle's) is refused too.
  CHECK_THROWS_AS(SimulateTrajectory(plan, FileOf(BundledPlan("water_bottle", 0.0405, "carpet"), 100.0)), InputError);
  samples.plan_time.pop_back();  // columns of different lengths
  CHECK_THROWS_AS(SimulateTrajectory(plan, samples), InputError);
}

}  // namespace
}  // namespace tippick
