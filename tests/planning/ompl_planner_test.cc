// Tests of ompl_planner_test: written next.
#include <catch2/catch.hpp>
