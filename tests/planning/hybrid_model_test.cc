// Tests of hybrid_model_test: written next.
#include <catch2/catch.hpp>
