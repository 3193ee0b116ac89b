#include "tippick/hardware/reactive_machine.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace tippick {
namespace {

// Traces are built from the paper's guard table (Sec. V-B) and the +/-20 % torque error,
// not from the machine: a phase meant to hold a guard sits 10 % past its threshold even
// at the noise's worst, a phase meant not to hold it 10 % short of it.
constexpr double kRateHz = 100.0;
constexpr double kNoise = 0.2;       // the paper's torque estimate error
constexpr double kTauNoLoad = 0.05;  // tau_M, N m
constexpr double kMargin = 0.1;

const GuardSet kPaper = PaperGuards();

// A torque whose noisy reading (x (1 +/- kNoise)) is always above / below `threshold`.
double Above(double threshold) { return (1.0 + kMargin) * threshold / (1.0 - kNoise); }
double Below(double threshold) { return (1.0 - kMargin) * threshold / (1.0 + kNoise); }
// A sum tau_M1 + tau_M2 whose noisy load (sum - tau_M) is always above / below `threshold`.
double SumAbove(double threshold) { return Above(threshold + kTauNoLoad); }
double SumBelow(double threshold) { return Below(threshold + kTauNoLoad); }

struct Phase {
  int samples;
  double theta_from, theta_to;  // theta_M1, linear over the phase, rad
  double tau1, tau2;            // noise-free torques, N m
};

struct Trace {
  std::vector<ReactiveSample> samples;
  std::vector<int> starts;  // index of each phase's first sample
};

// The phases one after the other at 100 Hz; torques times 1 + U(-noise, noise), seeded.
Trace Build(const std::vector<Phase>& phases, double noise, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> e(-noise, noise);
  Trace trace;
  for (const Phase& p : phases) {
    trace.starts.push_back(static_cast<int>(trace.samples.size()));
    for (int k = 0; k < p.samples; ++k) {
      const double f = p.samples > 1 ? static_cast<double>(k) / (p.samples - 1) : 0.0;
      ReactiveSample s;
      s.t = static_cast<double>(trace.samples.size()) / kRateHz;
      s.theta_m1 = p.theta_from + f * (p.theta_to - p.theta_from);
      s.theta_m2 = 0.0;
      s.tau_m1 = p.tau1 * (1.0 + e(rng));
      s.tau_m2 = p.tau2 * (1.0 + e(rng));
      trace.samples.push_back(s);
    }
  }
  return trace;
}

ReactiveOptions Options() {
  ReactiveOptions options;
  options.tau_no_load = kTauNoLoad;
  return options;
}

struct Change {
  int index;
  ReactiveState to;
  ReactiveGuard guard;
};

std::vector<Change> Run(ReactiveMachine& machine, const Trace& trace) {
  std::vector<Change> changes;
  for (int i = 0; i < static_cast<int>(trace.samples.size()); ++i) {
    const ReactiveStep step = machine.Step(trace.samples[i]);
    CHECK(step.state == machine.state());
    if (step.fired != ReactiveGuard::kNone) changes.push_back({i, step.state, step.fired});
  }
  return changes;
}

void Expect(const std::vector<Change>& got, const std::vector<Change>& want) {
  REQUIRE(got.size() == want.size());
  for (size_t k = 0; k < want.size(); ++k) {
    INFO("change " << k << ": " << ToString(got[k].guard) << " -> " << ToString(got[k].to));
    CHECK(got[k].guard == want[k].guard);
    CHECK(got[k].to == want[k].to);
    CHECK(got[k].index == want[k].index);
  }
}

// Picking phases, one per state of Fig. 6, each holding only the guard that ends it.
const Phase kOneFinger{50, 0.0, 0.0, 0.02, Below(kPaper.a_tau_m2)};
const Phase kSecondFinger{50, 0.0, 0.0, 0.05, Above(kPaper.a_tau_m2)};
const Phase kComOverPivot{50, 0.0, 0.4, SumBelow(kPaper.b0_load) - Below(kPaper.c0_tau_m2) * 0.8,
                          Below(kPaper.c0_tau_m2) * 0.8};
const Phase kRegraspDone{50, 0.4, 0.4, 0.05, Above(kPaper.c0_tau_m2)};
const Phase kWeightOnFingers{50, 0.4, 1.0, SumAbove(kPaper.b1_load) / 2,
                             SumAbove(kPaper.b1_load) / 2};
const Phase kLiftHeld{300, 1.0, 1.2, SumAbove(kPaper.b1_load) / 2, SumAbove(kPaper.b1_load) / 2};
const Phase kLiftFails{50, 1.0, 1.0, 0.1, Below(kPaper.d0_tau_m2)};
const Phase kRetryContact{50, 1.0, 1.0, 0.05, Above(kPaper.a_tau_m2)};

// The sample at which a guard robustly holding from phase `p` on fires: the debounce's Nth.
int FiresAt(const Trace& trace, int p, const ReactiveOptions& options) {
  return trace.starts[p] + options.debounce_samples - 1;
}

// The first sample more than `seconds` after sample `from`: when a state entered there times out.
int FirstAfter(const Trace& trace, int from, double seconds) {
  int i = from;
  while (trace.samples.at(i).t - trace.samples[from].t <= seconds) ++i;
  return i;
}

TEST_CASE("reactive machine: the phase values hold or miss each guard at any +/-20 % error",
          "[reactive]") {
  // The construction above, checked against the guard table at the noise's two ends.
  for (double f : {1.0 - kNoise, 1.0 + kNoise}) {
    CHECK(kOneFinger.tau2 * f < kPaper.a_tau_m2);
    CHECK(kSecondFinger.tau2 * f > kPaper.a_tau_m2);
    CHECK((kComOverPivot.tau1 + kComOverPivot.tau2) * f - kTauNoLoad < kPaper.b0_load);
    CHECK(kComOverPivot.tau2 * f < kPaper.c0_tau_m2);
    CHECK(kRegraspDone.tau2 * f > kPaper.c0_tau_m2);
    CHECK((kRegraspDone.tau1 + kRegraspDone.tau2) * f - kTauNoLoad > kPaper.b0_load);
    CHECK((kRegraspDone.tau1 + kRegraspDone.tau2) * f - kTauNoLoad < kPaper.b1_load);
    CHECK((kWeightOnFingers.tau1 + kWeightOnFingers.tau2) * f - kTauNoLoad > kPaper.b1_load);
    CHECK(kWeightOnFingers.tau2 * f > kPaper.d0_tau_m2);
    CHECK(kLiftFails.tau2 * f < kPaper.d0_tau_m2);
  }
}

TEST_CASE(
    "reactive machine: a noisy pick walks Regrasp CCW, Tip, Regrasp CW, Tip, Lift and is done",
    "[reactive]") {
  const ReactiveOptions options = Options();
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const Trace trace =
        Build({kOneFinger, kSecondFinger, kComOverPivot, kRegraspDone, kWeightOnFingers, kLiftHeld},
              kNoise, seed);
    ReactiveMachine machine(ReactiveTask::kPicking, kPaper, options);
    CHECK(machine.state() == ReactiveState::kRegraspCcw);
    CHECK(machine.motion().kind == MotionKind::kRegrasp);
    CHECK(machine.motion().omega_m1 == 0.0);
    CHECK(machine.motion().omega_m2 > 0.0);
    const std::vector<Change> changes = Run(machine, trace);
    const int lift = FiresAt(trace, 4, options);
    const int held = FirstAfter(trace, lift, options.timeouts.lift_hold_s);
    Expect(changes, {{FiresAt(trace, 1, options), ReactiveState::kTip, ReactiveGuard::kA0},
                     {FiresAt(trace, 2, options), ReactiveState::kRegraspCw, ReactiveGuard::kB0},
                     {FiresAt(trace, 3, options), ReactiveState::kTip, ReactiveGuard::kC0},
                     {lift, ReactiveState::kLift, ReactiveGuard::kB1},
                     {held, ReactiveState::kDone, ReactiveGuard::kLiftHeld}});
    CHECK(machine.finished());
    CHECK(machine.motion().kind == MotionKind::kHold);
    CHECK(machine.retries() == 0);
    REQUIRE(machine.transitions().size() == 5);
    CHECK(machine.transitions()[0].from == ReactiveState::kRegraspCcw);
    CHECK(machine.transitions()[0].t == trace.samples[FiresAt(trace, 1, options)].t);
  }
}

TEST_CASE("reactive machine: each state asks for its motion primitive", "[reactive]") {
  const ReactiveOptions options = Options();
  const ReactiveMachine pick(ReactiveTask::kPicking, kPaper, options);
  const ReactiveMachine place(ReactiveTask::kPlacing, kPaper, options);
  const MotionPrimitive tip = pick.MotionFor(ReactiveState::kTip);
  CHECK(tip.kind == MotionKind::kTip);
  CHECK(tip.omega_m1 == options.tip_rate);
  CHECK(tip.omega_m2 == options.tip_rate);
  CHECK(place.MotionFor(ReactiveState::kTip).omega_m1 == -options.tip_rate);
  const MotionPrimitive cw = pick.MotionFor(ReactiveState::kRegraspCw);
  CHECK(cw.kind == MotionKind::kRegrasp);
  CHECK(cw.omega_m1 == 0.0);
  CHECK(cw.omega_m2 == -options.regrasp_rate);
  const MotionPrimitive lift = pick.MotionFor(ReactiveState::kLift);
  CHECK(lift.kind == MotionKind::kLift);
  CHECK(lift.omega_m1 == options.lift_rate);
  CHECK(lift.omega_m2 == 0.0);
  CHECK(place.MotionFor(ReactiveState::kTouchdown).omega_m1 == -options.lift_rate);
  CHECK(pick.MotionFor(ReactiveState::kTimedOut).kind == MotionKind::kCoast);
  CHECK(pick.MotionFor(ReactiveState::kFailed).kind == MotionKind::kCoast);
}

TEST_CASE("reactive machine: a failed lift (D0) re-enters Regrasp CCW and A1 resumes the tip",
          "[reactive]") {
  const ReactiveOptions options = Options();
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const Trace trace =
        Build({kOneFinger, kSecondFinger, kComOverPivot, kRegraspDone, kWeightOnFingers, kLiftFails,
               kRetryContact, kWeightOnFingers, kLiftHeld},
              kNoise, seed);
    ReactiveMachine machine(ReactiveTask::kPicking, kPaper, options);
    const std::vector<Change> changes = Run(machine, trace);
    const int lift = FiresAt(trace, 7, options);
    const int held = FirstAfter(trace, lift, options.timeouts.lift_hold_s);
    Expect(changes, {{FiresAt(trace, 1, options), ReactiveState::kTip, ReactiveGuard::kA0},
                     {FiresAt(trace, 2, options), ReactiveState::kRegraspCw, ReactiveGuard::kB0},
                     {FiresAt(trace, 3, options), ReactiveState::kTip, ReactiveGuard::kC0},
                     {FiresAt(trace, 4, options), ReactiveState::kLift, ReactiveGuard::kB1},
                     {FiresAt(trace, 5, options), ReactiveState::kRegraspCcw, ReactiveGuard::kD0},
                     {FiresAt(trace, 6, options), ReactiveState::kTip, ReactiveGuard::kA1},
                     {lift, ReactiveState::kLift, ReactiveGuard::kB1},
                     {held, ReactiveState::kDone, ReactiveGuard::kLiftHeld}});
    CHECK(machine.retries() == 1);
  }
}

TEST_CASE("reactive machine: D0 once more than max_retries allows ends kFailed, coasting",
          "[reactive]") {
  ReactiveOptions options = Options();
  options.max_retries = 1;
  const Trace trace =
      Build({kOneFinger, kSecondFinger, kComOverPivot, kRegraspDone, kWeightOnFingers, kLiftFails,
             kRetryContact, kWeightOnFingers, kLiftFails},
            kNoise, 7);
  ReactiveMachine machine(ReactiveTask::kPicking, kPaper, options);
  const std::vector<Change> changes = Run(machine, trace);
  REQUIRE(!changes.empty());
  CHECK(changes.back().index == FiresAt(trace, 8, options));
  CHECK(changes.back().guard == ReactiveGuard::kRetries);
  CHECK(machine.state() == ReactiveState::kFailed);
  CHECK(machine.motion().kind == MotionKind::kCoast);
}

// Placing (Fig. 8, the pick reversed): Touchdown, Tip CW, Regrasp CCW, Tip CW, Regrasp CW.
const Phase kHeldLowering{50, 1.0, 0.9, SumAbove(kPaper.touchdown_load) / 2,
                          SumAbove(kPaper.touchdown_load) / 2};
const Phase kTouchedDown{50, 0.9, 0.9, 0.15, 0.15};
const Phase kPlaceComOverPivot{50, 0.9, 0.5, kComOverPivot.tau1, kComOverPivot.tau2};
const Phase kPlaceRegraspDone{50, 0.5, 0.5, 0.05, Above(kPaper.c0_tau_m2)};
const Phase kTipBack{50, 0.5, 0.1, 0.05, Above(kPaper.c0_tau_m2)};
const Phase kFlat{50, 0.0, 0.0, 0.05, Above(kPaper.c0_tau_m2)};
const Phase kReleased{50, 0.0, 0.0, 0.03, Below(kPaper.d0_tau_m2)};

TEST_CASE(
    "reactive machine: a noisy place walks Touchdown, Tip, Regrasp CCW, Tip, Regrasp CW and is "
    "done",
    "[reactive]") {
  for (double f : {1.0 - kNoise, 1.0 + kNoise}) {
    CHECK((kHeldLowering.tau1 + kHeldLowering.tau2) * f - kTauNoLoad > kPaper.touchdown_load);
    CHECK((kTouchedDown.tau1 + kTouchedDown.tau2) * f - kTauNoLoad < kPaper.touchdown_load);
    CHECK((kTouchedDown.tau1 + kTouchedDown.tau2) * f - kTauNoLoad > kPaper.b0_load);
    CHECK(kPlaceRegraspDone.tau2 * f > kPaper.d0_tau_m2);
  }
  const ReactiveOptions options = Options();
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const Trace trace = Build({kHeldLowering, kTouchedDown, kPlaceComOverPivot, kPlaceRegraspDone,
                               kTipBack, kFlat, kReleased},
                              kNoise, seed);
    ReactiveMachine machine(ReactiveTask::kPlacing, kPaper, options);
    CHECK(machine.state() == ReactiveState::kTouchdown);
    const std::vector<Change> changes = Run(machine, trace);
    Expect(changes, {{FiresAt(trace, 1, options), ReactiveState::kTip, ReactiveGuard::kTouchdown},
                     {FiresAt(trace, 2, options), ReactiveState::kRegraspCcw, ReactiveGuard::kB0},
                     {FiresAt(trace, 3, options), ReactiveState::kTip, ReactiveGuard::kC0},
                     {FiresAt(trace, 5, options), ReactiveState::kRegraspCw, ReactiveGuard::kFlat},
                     {FiresAt(trace, 6, options), ReactiveState::kDone, ReactiveGuard::kReleased}});
    CHECK(machine.motion().kind == MotionKind::kHold);
  }
}

TEST_CASE("reactive machine: a guard that never fires ends kTimedOut with coast, per state",
          "[reactive]") {
  const ReactiveOptions options = Options();
  SECTION("Regrasp CCW, the second finger never touches") {
    const Trace trace = Build({{1200, 0.0, 0.0, 0.02, Below(kPaper.a_tau_m2)}}, kNoise, 3);
    ReactiveMachine machine(ReactiveTask::kPicking, kPaper, options);
    const std::vector<Change> changes = Run(machine, trace);
    const int expected = FirstAfter(trace, 0, options.timeouts.regrasp_ccw_s);
    Expect(changes, {{expected, ReactiveState::kTimedOut, ReactiveGuard::kTimeout}});
    CHECK(machine.motion().kind == MotionKind::kCoast);
    CHECK(machine.motion().omega_m1 == 0.0);
    CHECK(machine.motion().omega_m2 == 0.0);
  }
  SECTION("Tip, the CoM never comes above the pivot: timed from the state's entry") {
    const Trace trace = Build(
        {kOneFinger, kSecondFinger, {2000, 0.0, 1.0, 0.05, Above(kPaper.a_tau_m2)}}, kNoise, 4);
    ReactiveMachine machine(ReactiveTask::kPicking, kPaper, options);
    const std::vector<Change> changes = Run(machine, trace);
    const int tip = FiresAt(trace, 1, options);
    const int expected = FirstAfter(trace, tip, options.timeouts.tip_s);
    Expect(changes, {{tip, ReactiveState::kTip, ReactiveGuard::kA0},
                     {expected, ReactiveState::kTimedOut, ReactiveGuard::kTimeout}});
    CHECK(machine.motion().kind == MotionKind::kCoast);
  }
  SECTION("Touchdown never detected") {
    const Trace trace =
        Build({{1200, 1.0, 0.5, kHeldLowering.tau1, kHeldLowering.tau2}}, kNoise, 5);
    ReactiveMachine machine(ReactiveTask::kPlacing, kPaper, options);
    const std::vector<Change> changes = Run(machine, trace);
    const int expected = FirstAfter(trace, 0, options.timeouts.touchdown_s);
    Expect(changes, {{expected, ReactiveState::kTimedOut, ReactiveGuard::kTimeout}});
    CHECK(machine.motion().kind == MotionKind::kCoast);
  }
}

TEST_CASE("reactive machine: a spike shorter than the debounce does not switch state",
          "[reactive]") {
  const ReactiveOptions options = Options();
  REQUIRE(options.debounce_samples == 3);
  for (int spike = 1; spike <= 3; ++spike) {
    Trace trace = Build({kOneFinger}, kNoise, 11);
    for (int k = 0; k < spike; ++k) trace.samples[20 + k].tau_m2 = 0.45;  // far over A0's 0.12
    ReactiveMachine machine(ReactiveTask::kPicking, kPaper, options);
    const std::vector<Change> changes = Run(machine, trace);
    if (spike < options.debounce_samples) {
      CHECK(changes.empty());
      CHECK(machine.state() == ReactiveState::kRegraspCcw);
    } else {
      Expect(changes, {{20 + spike - 1, ReactiveState::kTip, ReactiveGuard::kA0}});
    }
  }
}

// Feeds a noise-free prefix, then `n` copies of `probe`; returns the last step.
ReactiveStep Probe(ReactiveTask task, const std::vector<Phase>& prefix, ReactiveSample probe, int n,
                   ReactiveState expected_before) {
  ReactiveMachine machine(task, kPaper, Options());
  const Trace trace = Build(prefix, 0.0, 1);
  for (const ReactiveSample& s : trace.samples) machine.Step(s);
  REQUIRE(machine.state() == expected_before);
  ReactiveStep step;
  for (int k = 0; k < n; ++k) {
    probe.t = trace.samples.empty() ? 0.01 * k : trace.samples.back().t + 0.01 * (k + 1);
    step = machine.Step(probe);
  }
  return step;
}

TEST_CASE("reactive machine: each guard fires just past its threshold and not just short of it",
          "[reactive]") {
  constexpr double eps = 1e-9;
  const int n = Options().debounce_samples;
  const double mid =
      0.5 * (kPaper.b0_load + kPaper.b1_load) + kTauNoLoad;  // a load no Tip guard sees
  struct Case {
    const char* name;
    ReactiveTask task;
    std::vector<Phase> prefix;
    ReactiveState before;
    ReactiveSample below, above;  // just short of / just past the threshold (t set by Probe)
    ReactiveGuard fires;
    bool fires_above;  // the guard holds on the `above` side
  };
  const double a = kPaper.a_tau_m2, tol = kPaper.theta_m1_zero_tolerance;
  const std::vector<Phase> to_tip{kOneFinger, kSecondFinger};
  const std::vector<Phase> to_cw{kOneFinger, kSecondFinger, kComOverPivot};
  const std::vector<Phase> to_lift{kOneFinger, kSecondFinger, kComOverPivot, kRegraspDone,
                                   kWeightOnFingers};
  const std::vector<Phase> to_place_tip{kHeldLowering, kTouchedDown};
  const std::vector<Phase> to_place_ccw{kHeldLowering, kTouchedDown, kPlaceComOverPivot};
  const std::vector<Phase> to_place_tip2{kHeldLowering, kTouchedDown, kPlaceComOverPivot,
                                         kPlaceRegraspDone};
  const std::vector<Phase> to_release{kHeldLowering, kTouchedDown, kPlaceComOverPivot,
                                      kPlaceRegraspDone, kFlat};
  const std::vector<Case> cases = {
      {"A0 tau_M2",
       ReactiveTask::kPicking,
       {},
       ReactiveState::kRegraspCcw,
       {0, 0.0, 0, 0.02, a - eps},
       {0, 0.0, 0, 0.02, a + eps},
       ReactiveGuard::kA0,
       true},
      {"A0 theta_M1 = 0",
       ReactiveTask::kPicking,
       {},
       ReactiveState::kRegraspCcw,
       {0, tol - eps, 0, 0.02, 0.2},
       {0, tol + eps, 0, 0.02, 0.2},
       ReactiveGuard::kA0,
       false},
      {"A1 tau_M2",
       ReactiveTask::kPicking,
       {},
       ReactiveState::kRegraspCcw,
       {0, 0.5, 0, 0.02, a - eps},
       {0, 0.5, 0, 0.02, a + eps},
       ReactiveGuard::kA1,
       true},
      {"A1 theta_M1 > 0",
       ReactiveTask::kPicking,
       {},
       ReactiveState::kRegraspCcw,
       {0, tol - eps, 0, 0.02, 0.2},
       {0, tol + eps, 0, 0.02, 0.2},
       ReactiveGuard::kA1,
       true},
      {"B0",
       ReactiveTask::kPicking,
       to_tip,
       ReactiveState::kTip,
       {0, 0.2, 0, 0.0, kPaper.b0_load + kTauNoLoad - eps},
       {0, 0.2, 0, 0.0, kPaper.b0_load + kTauNoLoad + eps},
       ReactiveGuard::kB0,
       false},
      {"B1 load",
       ReactiveTask::kPicking,
       to_tip,
       ReactiveState::kTip,
       {0, 1.0, 0, 0.2, kPaper.b1_load + kTauNoLoad - 0.2 - eps},
       {0, 1.0, 0, 0.2, kPaper.b1_load + kTauNoLoad - 0.2 + eps},
       ReactiveGuard::kB1,
       true},
      {"B1 theta_M1 < pi/2",
       ReactiveTask::kPicking,
       to_tip,
       ReactiveState::kTip,
       {0, kPaper.b1_theta_m1_max - eps, 0, 0.3, 0.3},
       {0, kPaper.b1_theta_m1_max + eps, 0, 0.3, 0.3},
       ReactiveGuard::kB1,
       false},
      {"C0",
       ReactiveTask::kPicking,
       to_cw,
       ReactiveState::kRegraspCw,
       {0, 0.4, 0, mid - kPaper.c0_tau_m2, kPaper.c0_tau_m2 - eps},
       {0, 0.4, 0, mid - kPaper.c0_tau_m2, kPaper.c0_tau_m2 + eps},
       ReactiveGuard::kC0,
       true},
      {"D0",
       ReactiveTask::kPicking,
       to_lift,
       ReactiveState::kLift,
       {0, 1.0, 0, 0.1, kPaper.d0_tau_m2 - eps},
       {0, 1.0, 0, 0.1, kPaper.d0_tau_m2 + eps},
       ReactiveGuard::kD0,
       false},
      {"D0 touchdown",
       ReactiveTask::kPlacing,
       {},
       ReactiveState::kTouchdown,
       {0, 1.0, 0, 0.3, kPaper.touchdown_load + kTauNoLoad - 0.3 - eps},
       {0, 1.0, 0, 0.3, kPaper.touchdown_load + kTauNoLoad - 0.3 + eps},
       ReactiveGuard::kTouchdown,
       false},
      {"placing B0",
       ReactiveTask::kPlacing,
       to_place_tip,
       ReactiveState::kTip,
       {0, 0.7, 0, 0.0, kPaper.b0_load + kTauNoLoad - eps},
       {0, 0.7, 0, 0.0, kPaper.b0_load + kTauNoLoad + eps},
       ReactiveGuard::kB0,
       false},
      {"placing C0",
       ReactiveTask::kPlacing,
       to_place_ccw,
       ReactiveState::kRegraspCcw,
       {0, 0.5, 0, 0.05, kPaper.c0_tau_m2 - eps},
       {0, 0.5, 0, 0.05, kPaper.c0_tau_m2 + eps},
       ReactiveGuard::kC0,
       true},
      {"placing flat",
       ReactiveTask::kPlacing,
       to_place_tip2,
       ReactiveState::kTip,
       {0, tol - eps, 0, 0.05, 0.2},
       {0, tol + eps, 0, 0.05, 0.2},
       ReactiveGuard::kFlat,
       false},
      {"placing released",
       ReactiveTask::kPlacing,
       to_release,
       ReactiveState::kRegraspCw,
       {0, 0.0, 0, 0.03, kPaper.d0_tau_m2 - eps},
       {0, 0.0, 0, 0.03, kPaper.d0_tau_m2 + eps},
       ReactiveGuard::kReleased,
       false},
  };
  for (const Case& c : cases) {
    INFO(c.name);
    const ReactiveStep below = Probe(c.task, c.prefix, c.below, n, c.before);
    const ReactiveStep above = Probe(c.task, c.prefix, c.above, n, c.before);
    const ReactiveStep& holds = c.fires_above ? above : below;
    const ReactiveStep& misses = c.fires_above ? below : above;
    CHECK(holds.fired == c.fires);
    CHECK(misses.fired != c.fires);
    // One sample fewer than the debounce is not enough even on the firing side.
    CHECK(Probe(c.task, c.prefix, c.fires_above ? c.above : c.below, n - 1, c.before).fired ==
          ReactiveGuard::kNone);
  }
}

TEST_CASE("reactive machine: refuses options it cannot run and time running backwards",
          "[reactive]") {
  ReactiveOptions bad = Options();
  bad.debounce_samples = 0;
  CHECK_THROWS_AS(ReactiveMachine(ReactiveTask::kPicking, kPaper, bad), std::invalid_argument);
  bad = Options();
  bad.timeouts.tip_s = -1.0;
  CHECK_THROWS_AS(ReactiveMachine(ReactiveTask::kPicking, kPaper, bad), std::invalid_argument);
  ReactiveMachine machine(ReactiveTask::kPicking, kPaper, Options());
  machine.Step({1.0, 0, 0, 0, 0});
  CHECK_THROWS_AS(machine.Step({0.5, 0, 0, 0, 0}), std::invalid_argument);
  CHECK(std::string(ToString(ReactiveGuard::kB1)) == "B1");
  CHECK(std::string(ToString(ReactiveState::kTimedOut)) == "timed_out");
}

}  // namespace
}  // namespace tippick
