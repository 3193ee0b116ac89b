#pragma once
/// Monte-Carlo trials of a plan in the physics replay (simulation/physics.h): the
/// world differs from the plan's model by sampled noise, and each trial says whether
/// the pick or place still works, or why not.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "tippick/planning/plan.h"
#include "tippick/simulation/physics.h"

namespace tippick {

/// How far the real world may be from the plan's model. Each quantity is drawn
/// uniformly and independently per trial. Defaults: no noise.
struct NoiseModel {
  double com = 0.0;        ///< m: CoM offset, each body axis in [-com, com]
  double mass = 0.0;       ///< relative: mass x [1 - mass, 1 + mass]
  double mu_ground = 0.0;  ///< relative: ground friction x [1 - mu_ground, 1 + mu_ground]
  double mu_finger = 0.0;  ///< relative: finger friction likewise
  double finger = 0.0;     ///< m: gripper placement error along the object's surface at finger
                           ///< 1's first contact, in [-finger, finger] (the approach is guarded:
                           ///< it stops at contact, so the error is where, not how deep)
  double torque = 0.0;     ///< relative torque-sensing error: the replay's one reactive step, the
                           ///< guarded landing of a regrasp, senses finger 2's force with it

  bool IsNone() const;
};

/// The paper-like model (`--noise paper`, the default): CoM +/-3 mm, mass +/-10 %,
/// friction +/-20 % each, finger placement +/-1 mm, torque sensing +/-20 % (the paper's
/// figure for its current-based torque estimate).
NoiseModel PaperNoise();

/// Parses a noise SPEC: "none", "paper", or a comma list of NAME=VALUE with the
/// names of NoiseModel's fields (com, mass, mu_ground, mu_finger, finger, torque),
/// starting from no noise, e.g. "com=0.005,mu_ground=0.3"; "paper,com=0.005" starts
/// from the paper's model. Throws InputError(kInvalidData) naming the bad item
/// (unknown name, not a number, negative, relative value >= 1).
NoiseModel ParseNoiseSpec(const std::string& spec);

/// The SPEC that ParseNoiseSpec reads back to the same model ("none" or every field).
std::string NoiseSpec(const NoiseModel& noise);

/// The perturbation of trial `trial` (0-based): a function of (noise, seed, trial,
/// tangent) only, so trials can run in any order or split across processes. The
/// placement error is along `tangent` (unit; PlacementTangent of the plan).
PhysicalPerturbation SampleNoise(const NoiseModel& noise, std::uint64_t seed, int trial,
                                 const Vec2& tangent = Vec2(1.0, 0.0));

/// The surface tangent at finger 1's first contact (the normal turned clockwise), or
/// +x when the first waypoint has no finger-1 contact.
Vec2 PlacementTangent(const Plan& plan);

/// One failed trial.
struct TrialFailure {
  int trial = 0;
  FailureReason reason = FailureReason::kNone;
  double t = 0.0;        ///< simulation time of the failure, s
  std::string message;   ///< what happened, one line
};

/// m: the largest `com` and `finger` noise (ParseNoiseSpec): 5 cm, about half the
/// objects' width and seventeen times the paper's 3 mm. Beyond it a CoM leaves the
/// object (at 1e300 m MuJoCo refused the inertia, exit 70) and a finger misses it
/// by more than its size (at 1e300 m the replay never ended).
inline constexpr double kMaxNoiseOffset = 0.05;

/// The most trials RunTrials or RunTrialBatches run in one call (all batches together):
/// each keeps a small result (about 64 bytes, a message only when it fails) until the
/// report is assembled, so 1e6 trials need under 100 MB; at a few seconds a trial they
/// run for weeks. More is refused before anything is allocated or run.
inline constexpr int kMaxTrials = 1'000'000;

/// What a batch of trials found.
struct TrialsReport {
  int trials = 0;
  int successes = 0;
  std::vector<TrialFailure> failures;      ///< in trial order
  std::vector<std::uint64_t> state_hashes;  ///< every trial's SimulationResult::state_hash, in trial order
  ReplayGuards guards = ReplayGuards::kOpenLoop;  ///< how the trials were replayed
};

/// The worker threads that run `jobs` trials when `threads` are asked for: 0 means one
/// per core (std::thread::hardware_concurrency()); the result is clamped to [1, jobs].
/// Throws InputError(kInvalidData) for threads < 0.
int TrialThreads(int threads, int jobs);

/// Runs `trials` replays of a solved plan, trial k perturbed by SampleNoise(noise,
/// seed, k), on TrialThreads(threads, trials) threads (1: one after another on the
/// calling thread). Each trial is a function of (plan, settings, noise, seed, k)
/// alone and the report is assembled in trial order, so it is the same for any
/// number of threads. `progress(done, trials)` is called on the calling thread after
/// each finished trial, done = 1, 2, ..., trials. Throws InputError for a plan that is
/// not solved, and for trials outside [1, kMaxTrials]; an exception in a trial stops
/// the others and is rethrown here.
TrialsReport RunTrials(const Plan& plan, int trials, const NoiseModel& noise, std::uint64_t seed,
                       const SimulationSettings& settings = {},
                       const std::function<void(int, int)>& progress = nullptr, int threads = 0);

/// One batch of RunTrialBatches: `trials` replays of `plan`, trial k perturbed by
/// SampleNoise(noise, seed, k), as RunTrials; of `trajectory` (SimulateTrajectory) when
/// one is given.
struct TrialBatch {
  Plan plan;
  int trials = 0;
  NoiseModel noise;
  std::uint64_t seed = 0;
  SimulationSettings settings;
  std::optional<TrajectorySamples> trajectory;
};

/// Runs the trials of several batches (e.g. every case of a suite) on one pool of
/// TrialThreads(threads, all trials) threads, so a short batch does not leave a core
/// idle; report i is what RunTrials would return for batch i. `progress(done, total,
/// batch)` is called on the calling thread after each finished trial (done = 1, 2, ...,
/// total, the trials of all batches; `batch`: the one that trial belonged to).
std::vector<TrialsReport> RunTrialBatches(
    const std::vector<TrialBatch>& batches, int threads = 0,
    const std::function<void(int, int, std::size_t)>& progress = nullptr);

/// The report as one JSON object: {"trials", "successes", "replay": "open loop" or
/// "guarded", "failures": [{"trial", "reason", "t", "message"}]}.
std::string TrialsJson(const TrialsReport& report);

}  // namespace tippick
