#include "tippick/io/scene_file.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "io/yaml_field.h"
#include "tippick/errors.h"
#include "tippick/planning/printable.h"

namespace tippick {
namespace {

using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

const std::string kScenes = std::string(TIPPICK_SOURCE_DATA_DIR) + "/scenes/";

// The beverage container's silhouette standing at x = 0 (data/objects/beverage_container.yaml).
Polygon ContainerAtStart() {
  return Polygon({{-0.035, 0}, {0.035, 0}, {0.029, 0.125}, {-0.029, 0.125}});
}

// The one-line message of the InputError that parsing `text` throws, checking its kind.
std::string ParseError(const std::string& text) {
  try {
    ParseSceneYaml(text, "s.yaml");
  } catch (const InputError& e) {
    CHECK(e.kind() == InputErrorKind::kInvalidData);
    const std::string message = e.what();
    CHECK(message.find('\n') == std::string::npos);
    CHECK_THAT(message, StartsWith("s.yaml: "));
    return message;
  }
  FAIL("no InputError for:\n" << text);
  return "";
}

TEST_CASE("bundled scenes load", "[scene]") {
  const Scene left = ReadSceneFile(kScenes + "wall_left.yaml");
  CHECK(left.start_x == 0.0);
  REQUIRE(left.obstacles.size() == 1);
  CHECK(left.obstacles[0].name == "wall");
  CHECK(left.obstacles[0].polygon.size() == 4);
  CHECK(left.obstacles[0].polygon.Area() == Approx(0.01 * 0.3));

  const Scene right = ReadSceneFile(kScenes + "wall_right.yaml");
  REQUIRE(right.obstacles.size() == 1);
  CHECK(right.obstacles[0].polygon.AreaCentroid().x() == Approx(0.075));

  const Scene bin = ReadSceneFile(kScenes + "bin.yaml");
  REQUIRE(bin.obstacles.size() == 2);
  CHECK(bin.obstacles[0].name == "left_wall");
  CHECK(bin.obstacles[1].name == "right_wall");

  for (const Scene* scene : {&left, &right, &bin})
    CHECK_NOTHROW(ValidateSceneStart(*scene, ContainerAtStart()));
}

TEST_CASE("scene defaults and optional parts", "[scene]") {
  const Scene empty = ParseSceneYaml("{}", "s.yaml");
  CHECK(empty.start_x == 0.0);
  CHECK(empty.obstacles.empty());

  const Scene shifted = ParseSceneYaml("start_x: -0.25\nobstacles: []\n", "s.yaml");
  CHECK(shifted.start_x == -0.25);
  CHECK(shifted.obstacles.empty());

  // Unnamed obstacles are named by their place in the list; CW input is stored CCW;
  // a part below the ground is allowed.
  const Scene unnamed = ParseSceneYaml(
      "obstacles:\n"
      "  - name: a\n"
      "    polygon: [[0, 0], [1, 0], [1, 1]]\n"
      "  - polygon: [[2, -0.5], [2, 1], [3, 1], [3, -0.5]]\n",
      "s.yaml");
  REQUIRE(unnamed.obstacles.size() == 2);
  CHECK(unnamed.obstacles[1].name == "obstacles[1]");
  CHECK(unnamed.obstacles[1].polygon.Area() == Approx(1.5));
}

TEST_CASE("scene errors name the file, line and field", "[scene]") {
  CHECK_THAT(ParseError("start_x: [1, 2"), Contains("not valid YAML"));
  CHECK_THAT(ParseError("- 1\n- 2\n"), Contains("must be a mapping"));
  CHECK_THAT(ParseError("start_x: 0\nstart_y: 1\n"), Contains("line 2: start_y: unknown field"));
  CHECK_THAT(ParseError("start_x: abc\n"), Contains("line 1: start_x: 'abc' is not a number"));
  CHECK_THAT(ParseError("start_x: .nan\n"), Contains("start_x: must be a finite number"));
  CHECK_THAT(ParseError("start_x: .inf\n"), Contains("start_x: must be a finite number"));
  CHECK_THAT(ParseError("obstacles: {wall: 1}\n"),
             Contains("obstacles: expected a list of obstacles"));
  CHECK_THAT(ParseError("obstacles:\n  - 3\n"),
             Contains("line 2: obstacles[0]: expected a mapping"));
  CHECK_THAT(
      ParseError(
          "obstacles:\n  - name: w\n    colour: red\n    polygon: [[0, 0], [1, 0], [1, 1]]\n"),
      Contains("line 3: obstacles[0].colour: unknown field"));
  CHECK_THAT(ParseError("obstacles:\n  - name: w\n"),
             Contains("obstacles[0]: missing required field 'polygon'"));
  CHECK_THAT(ParseError("obstacles:\n  - polygon: 5\n"),
             Contains("obstacles[0].polygon: expected a list"));
  CHECK_THAT(ParseError("obstacles:\n  - polygon: [[0, 0], [1, .nan], [1, 1]]\n"),
             Contains("obstacles[0].polygon[1][1]: must be a finite number"));
  CHECK_THAT(ParseError("obstacles:\n  - polygon: [[0, 0], [1, 0, 2], [1, 1]]\n"),
             Contains("obstacles[0].polygon[1]: expected [x, y]"));
}

TEST_CASE("scene obstacles must be valid polygons with usable names", "[scene]") {
  const std::string bowtie =
      ParseError("obstacles:\n  - name: wall\n    polygon: [[0, 0], [1, 1], [1, 0], [0, 1]]\n");
  CHECK_THAT(bowtie,
             Contains("line 3: obstacles[0].polygon: obstacle 'wall': polygon is not simple"));
  CHECK_THAT(ParseError("obstacles:\n  - name: wall\n    polygon: [[0, 0], [1, 1]]\n"),
             Contains("obstacle 'wall': polygon has 2"));
  CHECK_THAT(ParseError("obstacles:\n  - name: wall\n    polygon: [[0, 0], [1, 1], [2, 2]]\n"),
             Contains("obstacle 'wall': polygon is degenerate"));
  CHECK_THAT(
      ParseError("obstacles:\n  - name: pit\n    polygon: [[0, -1], [1, -1], [1, 0], [0, 0]]\n"),
      Contains("obstacle 'pit' lies entirely below the ground"));
  CHECK_THAT(ParseError("obstacles:\n"
                        "  - name: w\n    polygon: [[0, 0], [1, 0], [1, 1]]\n"
                        "  - name: w\n    polygon: [[2, 0], [3, 0], [3, 1]]\n"),
             Contains("line 4: obstacles[1].name: obstacle name 'w' is used twice"));
  CHECK_THAT(ParseError("obstacles:\n  - name: ''\n    polygon: [[0, 0], [1, 0], [1, 1]]\n"),
             Contains("obstacles[0].name: must not be empty"));
  CHECK_THAT(ParseError("obstacles:\n  - name: \"a\\nb\"\n    polygon: [[0, 0], [1, 0], [1, 1]]\n"),
             Contains("obstacles[0].name: must not contain control characters"));
  CHECK_THAT(ParseError("obstacles:\n  - name: [a]\n    polygon: [[0, 0], [1, 0], [1, 1]]\n"),
             Contains("obstacles[0].name: expected a string"));
}

TEST_CASE("scene limits, duplicate keys and bad text are refused naming the field", "[scene][limits]") {
  CHECK_THAT(ParseError("start_x: 1e16\n"), Contains("line 1: start_x: |1e16| is more than 10 m"));
  CHECK(ParseSceneYaml("start_x: -10\n", "s.yaml").start_x == -10.0);  // the bound itself
  CHECK_THAT(ParseError("obstacles:\n  - polygon: [[0.1, 0], [0.2, 0], [0.2, 10.5]]\n"),
             Contains("obstacles[0].polygon[2][1]: |10.5| is more than 10 m"));
  CHECK_THAT(ParseError("start_x: 0\nobstacles: []\nstart_x: 1\n"), Contains("line 3: start_x: duplicate key"));
  CHECK_THAT(ParseError("obstacles:\n  - {name: a, polygon: [[0.1, 0], [0.2, 0], [0.2, 0.1]], name: b}\n"),
             Contains("obstacles[0].name: duplicate key"));
  CHECK_THAT(ParseError("obstacles:\n  - name: \"a\xc3\"\n    polygon: [[0.1, 0], [0.2, 0], [0.2, 0.1]]\n"),
             Contains("obstacles[0].name: text is not valid UTF-8"));
  // Accented names are UTF-8 and welcome.
  CHECK(ParseSceneYaml("obstacles:\n  - name: \"mur \xc3\xa0 gauche\"\n    polygon: [[0.1, 0], [0.2, 0], [0.2, 0.1]]\n",
                       "s.yaml").obstacles.front().name == "mur \xc3\xa0 gauche");
  std::string many = "obstacles:\n  - polygon: [";
  for (int k = 0; k < 2001; ++k) many += (k ? ", [" : "[") + std::to_string(0.5 + 0.1 * std::cos(k * 0.00314)) + ", " +
                                          std::to_string(0.1 + 0.1 * std::sin(k * 0.00314)) + "]";
  CHECK_THAT(ParseError(many + "]\n"), Contains("obstacles[0].polygon: 2001 vertices; an obstacle has at most 2000"));
}

TEST_CASE("UTF-8 as the YAML readers check it: well-formed sequences only", "[scene][yaml]") {
  CHECK(tippick::IsValidUtf8(""));
  CHECK(tippick::IsValidUtf8("plain ASCII"));
  CHECK(tippick::IsValidUtf8("\xc3\xa0 \xe2\x82\xac \xf0\x9f\x98\x80"));  // U+00E0, U+20AC, U+1F600
  CHECK(tippick::IsValidUtf8("\xf4\x8f\xbf\xbf"));                        // U+10FFFF, the last code point
  CHECK_FALSE(tippick::IsValidUtf8("\xff"));                                 // never a UTF-8 byte
  CHECK_FALSE(tippick::IsValidUtf8("\x80"));                                 // a continuation byte alone
  CHECK_FALSE(tippick::IsValidUtf8("\xc3"));                                 // truncated
  CHECK_FALSE(tippick::IsValidUtf8("\xe2\x82"));                             // truncated
  CHECK_FALSE(tippick::IsValidUtf8("\xc0\xaf"));                             // overlong '/'
  CHECK_FALSE(tippick::IsValidUtf8("\xe0\x80\xaf"));                         // overlong '/'
  CHECK_FALSE(tippick::IsValidUtf8("\xed\xa0\x80"));                         // a surrogate, U+D800
  CHECK_FALSE(tippick::IsValidUtf8("\xf4\x90\x80\x80"));                     // U+110000
}

TEST_CASE("an alias bomb is refused by the node count, not expanded", "[scene][yaml]") {
  // Ten levels of ten aliases each name 1e10 vertices in a few hundred bytes.
  std::string text = "a0: &a0 [0.1, 0.1]\n";
  for (int level = 1; level <= 10; ++level) {
    const std::string prev = "*a" + std::to_string(level - 1);
    text += "a" + std::to_string(level) + ": &a" + std::to_string(level) + " [";
    for (int k = 0; k < 10; ++k) text += (k ? ", " : "") + prev;
    text += "]\n";
  }
  CHECK_THAT(ParseError(text), Contains("more than 2000000 YAML nodes"));
}

TEST_CASE("a missing scene file is unreadable, not bad data", "[scene]") {
  try {
    ReadSceneFile(kScenes + "no_such_scene.yaml");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.kind() == InputErrorKind::kUnreadable);
    CHECK_THAT(e.what(), Contains("no_such_scene.yaml: no such file"));
  }
  try {
    ReadSceneFile(kScenes);
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.kind() == InputErrorKind::kUnreadable);
  }
}

TEST_CASE("an obstacle overlapping the object's start pose is bad input", "[scene]") {
  Scene scene = ParseSceneYaml(
      "obstacles:\n"
      "  - name: post\n"
      "    polygon: [[0.1, 0], [0.12, 0], [0.12, 0.1], [0.1, 0.1]]\n"
      "  - name: wall\n"
      "    polygon: [[0.03, 0], [0.05, 0], [0.05, 0.3], [0.03, 0.3]]\n",
      "s.yaml");
  try {
    ValidateSceneStart(scene, ContainerAtStart());
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.kind() == InputErrorKind::kInvalidData);
    CHECK(std::string(e.what()) == "scene: obstacle 'wall' overlaps the object's start pose");
  }
  // A hair's gap is no overlap: the wall moved to just clear the base corner.
  scene.obstacles.pop_back();
  scene.obstacles.push_back(
      Obstacle{"wall", Polygon({{0.0351, 0}, {0.05, 0}, {0.05, 0.3}, {0.0351, 0.3}})});
  CHECK_NOTHROW(ValidateSceneStart(scene, ContainerAtStart()));
  // An obstacle hanging over the object, not touching it, is fine; one inside it is not.
  scene.obstacles.push_back(
      Obstacle{"shelf", Polygon({{-0.1, 0.13}, {0.1, 0.13}, {0.1, 0.14}, {-0.1, 0.14}})});
  CHECK_NOTHROW(ValidateSceneStart(scene, ContainerAtStart()));
  scene.obstacles.push_back(
      Obstacle{"pebble", Polygon({{-0.001, 0.05}, {0.001, 0.05}, {0, 0.052}})});
  CHECK_THROWS_WITH(ValidateSceneStart(scene, ContainerAtStart()),
                    "scene: obstacle 'pebble' overlaps the object's start pose");
}

}  // namespace
}  // namespace tippick
