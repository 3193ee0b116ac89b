#include "tippick/simulation/monte_carlo.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include <catch2/catch.hpp>

#include "simulation/simulation_test_util.h"
#include "tippick/errors.h"
#include "tippick/io/simulation_report.h"

namespace tippick {
namespace {

TEST_CASE("noise specs: none, paper, overrides, and clear errors", "[simulation][noise]") {
  CHECK(ParseNoiseSpec("none").IsNone());
  const NoiseModel paper = ParseNoiseSpec("paper");
  CHECK(paper.com == 0.003);
  CHECK(paper.mu_ground == 0.2);
  CHECK(paper.torque == 0.2);  // the paper's +/-20 % torque estimate
  const NoiseModel mixed = ParseNoiseSpec("paper, com=0.005,mu_finger=0");
  CHECK(mixed.com == 0.005);
  CHECK(mixed.mu_finger == 0.0);
  CHECK(mixed.mass == paper.mass);
  const NoiseModel only = ParseNoiseSpec("mu_ground=0.3");
  CHECK(only.mu_ground == 0.3);
  CHECK(only.com == 0.0);
  // NoiseSpec reads back to the same model.
  for (const NoiseModel& n : {paper, mixed, only, NoiseModel{}}) {
    const NoiseModel back = ParseNoiseSpec(NoiseSpec(n));
    CHECK(NoiseSpec(back) == NoiseSpec(n));
    CHECK(back.com == n.com);
    CHECK(back.mu_ground == n.mu_ground);
  }
  for (const char* bad : {"", "loud", "com", "com=x", "com=-1", "mass=1", "mu_ground=1.5", "paper,wind=2", "com=inf",
                          "none,none"}) {
    INFO(bad);
    CHECK_THROWS_AS(ParseNoiseSpec(bad), InputError);
  }
}

TEST_CASE("noise samples: inside the model's bounds, a function of (seed, trial) only", "[simulation][noise]") {
  const NoiseModel noise = PaperNoise();
  double mean_mu = 0.0, lo = INFINITY, hi = -INFINITY;
  constexpr int kTrials = 2000;
  for (int k = 0; k < kTrials; ++k) {
    const PhysicalPerturbation p = SampleNoise(noise, 7, k);
    CHECK(std::abs(p.com_offset.x()) <= noise.com);
    CHECK(std::abs(p.com_offset.y()) <= noise.com);
    CHECK(std::abs(p.mass_scale - 1) <= noise.mass);
    CHECK(std::abs(p.mu_ground_scale - 1) <= noise.mu_ground);
    CHECK(std::abs(p.mu_finger_scale - 1) <= noise.mu_finger);
    CHECK(p.finger_offset.norm() <= noise.finger);
    CHECK(p.finger_offset.y() == 0.0);  // along the default tangent, +x
    CHECK(std::abs(p.force_sensing_scale - 1) <= noise.torque);
    mean_mu += p.mu_ground_scale / kTrials;
    lo = std::min(lo, p.mu_ground_scale);
    hi = std::max(hi, p.mu_ground_scale);
  }
  // Uniform on [0.8, 1.2]: mean 1 (standard error 0.115 / sqrt(2000) = 0.0026), and
  // the samples come close to both ends.
  CHECK(mean_mu == Approx(1.0).margin(0.01));
  CHECK(lo < 0.81);
  CHECK(hi > 1.19);
  // Same (seed, trial), same sample, whatever was drawn before; another seed differs.
  const PhysicalPerturbation a = SampleNoise(noise, 7, 42), b = SampleNoise(noise, 7, 42), c = SampleNoise(noise, 8, 42);
  CHECK(a.com_offset == b.com_offset);
  CHECK(a.mu_ground_scale == b.mu_ground_scale);
  CHECK(a.mu_ground_scale != c.mu_ground_scale);
  // No noise: no perturbation at all.
  const PhysicalPerturbation none = SampleNoise(NoiseModel{}, 7, 3);
  CHECK(none.com_offset.isZero());
  CHECK(none.mass_scale == 1.0);
  CHECK(none.finger_offset.isZero());
  CHECK(none.force_sensing_scale == 1.0);
  // The torque noise alone moves only the sensing.
  NoiseModel torque_only;
  torque_only.torque = 0.2;
  const PhysicalPerturbation t = SampleNoise(torque_only, 7, 3);
  CHECK(t.force_sensing_scale != 1.0);
  CHECK(t.mass_scale == 1.0);
  CHECK(t.com_offset.isZero());
}

TEST_CASE("thread counts: 0 is one per core, clamped to the trials; negative is an error", "[simulation][threads]") {
  CHECK(TrialThreads(1, 10) == 1);
  CHECK(TrialThreads(8, 3) == 3);
  CHECK(TrialThreads(2, 1) == 1);
  const int all = TrialThreads(0, 1000);
  CHECK(all >= 1);
  CHECK(all == std::max(1, static_cast<int>(std::thread::hardware_concurrency())));
  CHECK(TrialThreads(0, 1) == 1);
  CHECK_THROWS_AS(TrialThreads(-1, 10), InputError);
  // An exception in a trial (here: the plan is not solved) reaches the caller.
  Plan unsolved;
  unsolved.status = PlanStatus::kInfeasible;
  CHECK_THROWS_AS(RunTrials(unsolved, 4, PaperNoise(), 1, {}, nullptr, 2), InputError);
}

TEST_CASE("more than kMaxTrials trials are refused before any runs", "[simulation][limits]") {
  Plan unsolved;  // a trial of it would fail with its own message
  unsolved.status = PlanStatus::kInfeasible;
  int calls = 0;
  const auto count = [&](int, int, std::size_t) { ++calls; };
  const TrialBatch half{unsolved, kMaxTrials / 2 + 1, NoiseModel{}, 1, {}, std::nullopt};
  try {
    RunTrialBatches({half, half}, 1, count);
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK_THAT(e.what(), Catch::Matchers::Contains("more than 1000000 trials"));
  }
  CHECK(calls == 0);
  CHECK_THROWS_WITH(RunTrials(unsolved, kMaxTrials + 1, NoiseModel{}, 1),
                    Catch::Matchers::Contains("from 1 to 1000000"));
}

TEST_CASE("trials on several threads report exactly what one thread does", "[simulation][threads]") {
  // The aluminium foil carton's pick at paper noise, seed 7: trials 0 and 3 fail (the
  // pivot slides), 1 and 2 succeed, so every field of a failure is compared.
  const Plan plan = test::BundledPlan("aluminum_foil_carton", 0.0455, "carpet");
  constexpr std::uint64_t kSeed = 7;
  constexpr int kTrials = 4;
  const auto run = [&](int threads) {
    std::vector<int> calls;
    const std::thread::id caller = std::this_thread::get_id();
    const TrialsReport report = RunTrials(
        plan, kTrials, PaperNoise(), kSeed, {},
        [&](int done, int total) {
          CHECK(std::this_thread::get_id() == caller);  // the callback needs no locking
          CHECK(total == kTrials);
          calls.push_back(done);
        },
        threads);
    CHECK(calls == std::vector<int>{1, 2, 3, 4});
    return report;
  };
  const TrialsReport one = run(1);
  REQUIRE(one.trials == kTrials);
  REQUIRE(one.state_hashes.size() == kTrials);
  CHECK(one.successes == 2);
  CHECK(one.failures.size() == 2);
  const auto same = [&](const TrialsReport& other) {
    CHECK(other.trials == one.trials);
    CHECK(other.successes == one.successes);
    CHECK(other.state_hashes == one.state_hashes);
    REQUIRE(other.failures.size() == one.failures.size());
    for (std::size_t i = 0; i < one.failures.size(); ++i) {
      CHECK(other.failures[i].trial == one.failures[i].trial);
      CHECK(other.failures[i].reason == one.failures[i].reason);
      CHECK(other.failures[i].t == one.failures[i].t);
      CHECK(other.failures[i].message == one.failures[i].message);
    }
    CHECK(TrialsJson(other) == TrialsJson(one));
  };
  same(run(3));  // more threads than cores, and than trials per thread
  // Batches share one pool; each report is what RunTrials gives for that batch alone.
  std::vector<std::size_t> order;
  const std::vector<TrialsReport> batches = RunTrialBatches(
      {TrialBatch{plan, 1, NoiseModel{}, 9, {}, std::nullopt}, TrialBatch{plan, kTrials, PaperNoise(), kSeed, {}, std::nullopt}}, 2,
      [&](int done, int total, std::size_t batch) {
        CHECK(done == static_cast<int>(order.size()) + 1);
        CHECK(total == kTrials + 1);
        order.push_back(batch);
      });
  REQUIRE(batches.size() == 2);
  CHECK(batches[0].successes == (SimulatePlan(plan).success ? 1 : 0));  // the noise-free replay
  same(batches[1]);
  CHECK(std::count(order.begin(), order.end(), 1u) == kTrials);
}

TEST_CASE("the paper's Table I as bundled: 34 rows, read strictly", "[simulation][report]") {
  const std::vector<PaperRow> rows = ReadPaperTable(TIPPICK_TEST_DATA_DIR "/../../data/benchmarks/table1_paper.csv");
  REQUIRE(rows.size() == 34);
  CHECK(rows.front().object == "Cylinder");
  CHECK(rows.front().trials == 5);
  int placing = 0, placing_successes = 0;
  for (const PaperRow& r : rows) {
    if (r.task == "placing") {
      placing += r.trials;
      placing_successes += r.successes;
    }
  }
  // The paper's text: placing 20 of 30 (67 %).
  CHECK(placing == 30);
  CHECK(placing_successes == 20);

  auto write = [&](const char* name, const char* text) {
    const std::string path = "/tmp/tippick_paper_" + std::string(name) + ".csv";
    std::ofstream(path) << text;
    return path;
  };
  const char* header = "object_id,object,mass_g,task,platform,surface,trials,successes\n";
  CHECK_THROWS_AS(ReadPaperTable(write("header", "id,object\n1,x\n")), InputError);
  CHECK_THROWS_AS(ReadPaperTable(write("columns", (std::string(header) + "1,x,3,picking\n").c_str())), InputError);
  CHECK_THROWS_AS(ReadPaperTable(write("count", (std::string(header) + "1,x,3,picking,DD arm,rubber,5,six\n").c_str())),
                  InputError);
  CHECK_THROWS_AS(ReadPaperTable(write("more", (std::string(header) + "1,x,3,picking,DD arm,rubber,5,6\n").c_str())),
                  InputError);
  CHECK_THROWS_AS(ReadPaperTable("/no/such/table.csv"), InputError);
}

TEST_CASE("suite reports: totals, CSV, Markdown and SVG agree with the rows", "[simulation][report]") {
  PaperRow paper;
  paper.platform = "DD arm";
  paper.trials = 5;
  paper.successes = 4;
  std::vector<SimulationRow> rows(3);
  rows[0] = SimulationRow{"a_pick", Task::kPick, "rubber", paper, "solved", "analytic", 10, 9, {{"slid_at_pivot", 1}}};
  rows[1] = SimulationRow{"b_place", Task::kPlace, "mdf", std::nullopt, "solved", "ompl:RRT", 10, 10, {}};
  rows[2] = SimulationRow{"c_pick", Task::kPick, "carpet", paper, "infeasible: no antipodal pair, at all", "analytic", 0, 0, {}};
  const SimulationTotals t = TotalsOf(rows);
  CHECK(t.pick_trials == 10);
  CHECK(t.pick_successes == 9);
  CHECK(t.place_trials == 10);
  CHECK(t.paper_pick_trials == 10);
  CHECK(t.paper_pick_successes == 8);
  CHECK(t.pick_cases_without_plan == 1);  // c_pick: counted apart, not as trials
  CHECK(t.place_cases_without_plan == 0);

  const std::string csv = SimulationCsv(rows);
  std::istringstream lines(csv);
  std::string line;
  int count = 0;
  while (std::getline(lines, line)) {
    ++count;
    CHECK(std::count(line.begin(), line.end(), ',') == 12);  // the plan's comma is escaped
  }
  CHECK(count == 4);
  CHECK(csv.find("a_pick,pick,rubber,DD arm,5,4,80.0,solved,analytic,10,9,90.0,slid_at_pivot:1") != std::string::npos);

  const std::string md = SimulationMarkdown(rows, "t", "settings");
  CHECK(md.find("| picking | 90.0 % (9/10) | 80.0 % (8/10) |") != std::string::npos);
  CHECK(md.find("| placing | 100.0 % (10/10) | - |") != std::string::npos);
  CHECK(md.find("not in the simulation's rates: 1 picking and 0 placing cases") != std::string::npos);

  const std::string svg = SimulationSvg(rows, "t & <u>");
  CHECK(svg.find("t &amp; &lt;u&gt;") != std::string::npos);
  CHECK(svg.find("no plan") != std::string::npos);
  CHECK(svg.rfind("</svg>") != std::string::npos);
}

}  // namespace
}  // namespace tippick
