#pragma once
// The execution tests' plan: the bundled pick of the cylinder on rubber planned for the
// direct-drive arm (tests/data/plans/README.md), timed in joint space under the bundled
// arm file, as `tippick execute` and `tippick armsim` time it.

#include <catch2/catch.hpp>
#include <string>

#include "tippick/io/arm_file.h"
#include "tippick/io/plan_file.h"
#include "tippick/trajectory/trajectory.h"

namespace tippick::testing {

struct ArmPlan {
  Plan plan;
  DdArm arm;
  PlanTrajectory timed;
};

inline const ArmPlan& BundledArmPlan() {
  static const ArmPlan loaded = [] {
    ArmPlan p;
    p.plan =
        ReadPlanFile(std::string(TIPPICK_TEST_DATA_DIR) + "/plans/cylinder_rubber_arm_pick.json");
    p.arm = ReadArmFile(std::string(TIPPICK_SOURCE_DATA_DIR) + "/arms/dd_arm.yaml");
    p.timed = TimePlan(p.plan, EndEffectorLimits{}, p.arm);
    return p;
  }();
  REQUIRE(loaded.timed.ok);
  REQUIRE(loaded.timed.joint_space);
  return loaded;
}

}  // namespace tippick::testing
