// Golden replays: the MuJoCo state at the end of a few noise-free replays, hashed
// (SimulationResult::state_hash), with the number of steps taken. Any change to a
// plan's motion or to the replay shows here; a change that is meant updates these
// values in its own commit (the failing check prints the new ones).

#include <cstdint>
#include <string>

#include <catch2/catch.hpp>

#include "simulation/simulation_test_util.h"
#include "tippick/io/plan_file.h"
#include "tippick/simulation/physics.h"

namespace tippick {
namespace {

struct GoldenReplay {
  const char* name;
  std::uint64_t state_hash;
  long long sim_steps;
  bool success = true;
};

void CheckReplay(const Plan& plan, const GoldenReplay& golden, ReplayGuards guards = ReplayGuards::kOpenLoop) {
  SimulationSettings settings;
  settings.guards = guards;
  const SimulationResult r = SimulatePlan(plan, settings);
  INFO(golden.name << " (" << ReplayGuardsName(guards) << "): state_hash " << r.state_hash << "u, sim_steps " << r.sim_steps << ", "
                   << (r.success ? "success" : r.message));
  CHECK(r.success == golden.success);
  CHECK(r.state_hash == golden.state_hash);
  CHECK(r.sim_steps == golden.sim_steps);
}

// The default replay, open loop (no guards): what an arm playing the plan's trajectory does.
TEST_CASE("Golden replays: open-loop noise-free replays end in the recorded state", "[golden]") {
  const std::string dir = std::string(TIPPICK_TEST_DATA_DIR) + "/plans/";
  CheckReplay(test::BundledPlan("cylinder", 0.0505, "rubber"), {"cylinder rubber pick", 3959141369515037477u, 15952});
  CheckReplay(test::BundledPlan("water_bottle", 0.0405, "carpet"), {"water bottle carpet pick", 17847938584970988636u, 36192});
  CheckReplay(test::BundledPlan("potato_chip_carton", 0.0605, "rubber", Task::kPlace),
              {"potato chip carton rubber place", 17808684774098146428u, 23272});
  // Open loop, the lift starts on finger 2 alone and finger 1 slips 3.02 mm (the guard
  // that waits for finger 1 to touch saves it: the guarded case below).
  CheckReplay(ReadPlanFile(dir + "beverage_container_masking_tape_pick_lift.json"),
              {"KPIECE1 beverage container pick", 7301174239641403563u, 21288, false});
  CheckReplay(ReadPlanFile(dir + "potato_chip_carton_mdf_place_swing.json"),
              {"potato chip carton place", 290076001653633172u, 105284});  // places land blind: as guarded
}

// Guarded (SimulationSettings::guards): the default replay before the guards left it,
// state for state.
TEST_CASE("Golden replays: noise-free replays of analytic plans end in the recorded state", "[golden]") {
  CheckReplay(test::BundledPlan("cylinder", 0.0505, "rubber"), {"cylinder rubber pick", 14985345530652918174u, 15956}, ReplayGuards::kGuarded);
  CheckReplay(test::BundledPlan("water_bottle", 0.0405, "carpet"), {"water bottle carpet pick", 15770930387540909671u, 36212}, ReplayGuards::kGuarded);
  CheckReplay(test::BundledPlan("potato_chip_carton", 0.0605, "rubber", Task::kPlace),
              {"potato chip carton rubber place", 17808684774098146428u, 23272}, ReplayGuards::kGuarded);
}

TEST_CASE("Golden replays: noise-free replays of checked-in OMPL plans end in the recorded state", "[golden]") {
  const std::string dir = std::string(TIPPICK_TEST_DATA_DIR) + "/plans/";
  CheckReplay(ReadPlanFile(dir + "beverage_container_masking_tape_pick_lift.json"),
              {"KPIECE1 beverage container pick", 13804653819655194493u, 25243}, ReplayGuards::kGuarded);
  CheckReplay(ReadPlanFile(dir + "potato_chip_carton_mdf_place_swing.json"), {"potato chip carton place", 290076001653633172u, 105284}, ReplayGuards::kGuarded);
}

}  // namespace
}  // namespace tippick
