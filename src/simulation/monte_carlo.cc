// Monte-Carlo trials of a plan in the physics replay (monte_carlo.h).

#include "tippick/simulation/monte_carlo.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "tippick/errors.h"

namespace tippick {
namespace {

// SplitMix64: one well-mixed 64-bit value per call; the whole stream of trial k is
// fixed by (seed, k), independent of the other trials.
class TrialRandom {
 public:
  TrialRandom(std::uint64_t seed, int trial)
      : state_(seed ^ (0x9E3779B97F4A7C15ULL * (static_cast<std::uint64_t>(trial) + 1))) {}

  // Uniform in [-1, 1).
  double Symmetric() { return 2.0 * static_cast<double>(Next() >> 11) * 0x1.0p-53 - 1.0; }

 private:
  std::uint64_t Next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  std::uint64_t state_;
};

struct Field {
  const char* name;
  double NoiseModel::*value;
  bool relative;  // a fraction, < 1
};
constexpr Field kFields[] = {
    {"com", &NoiseModel::com, false},           {"mass", &NoiseModel::mass, true},
    {"mu_ground", &NoiseModel::mu_ground, true}, {"mu_finger", &NoiseModel::mu_finger, true},
    {"finger", &NoiseModel::finger, false},     {"torque", &NoiseModel::torque, true},
};

// Runs run(0), ..., run(count - 1), each once, on `workers` new threads, and calls
// report(done, j) on the calling thread after each finished job j (done = 1, 2, ...,
// in the order they finished), so the caller's callback needs no locking. An exception
// in a job or in report stops the jobs not yet started; after every thread has ended
// it is rethrown (report's first, else the lowest job's).
void RunPool(int workers, std::size_t count, const std::function<void(std::size_t)>& run,
             const std::function<void(int, std::size_t)>& report) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stop{false};
  std::vector<std::exception_ptr> errors(count);
  std::mutex mutex;  // guards finished and running
  std::condition_variable changed;
  std::vector<std::size_t> finished;
  int running = workers;
  const auto work = [&] {
    for (std::size_t j = 0; !stop && (j = next++) < count;) {
      try {
        run(j);
      } catch (...) {
        errors[j] = std::current_exception();
        stop = true;
        break;
      }
      {
        std::lock_guard<std::mutex> lock(mutex);
        finished.push_back(j);
      }
      changed.notify_one();
    }
    {
      std::lock_guard<std::mutex> lock(mutex);
      --running;
    }
    changed.notify_one();
  };
  std::vector<std::thread> pool;
  std::exception_ptr report_error;
  try {
    for (int i = 0; i < workers; ++i) pool.emplace_back(work);
    std::size_t reported = 0;
    std::unique_lock<std::mutex> lock(mutex);
    for (bool ended = false; !ended;) {
      changed.wait(lock, [&] { return finished.size() > reported || running == 0; });
      ended = running == 0;  // then finished is complete
      const std::vector<std::size_t> fresh(finished.begin() + static_cast<std::ptrdiff_t>(reported), finished.end());
      lock.unlock();
      for (std::size_t j : fresh) report(static_cast<int>(++reported), j);
      lock.lock();
    }
  } catch (...) {
    report_error = std::current_exception();
    stop = true;
  }
  for (std::thread& t : pool) t.join();
  if (report_error) std::rethrow_exception(report_error);
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

std::string Trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t") - a + 1);
}

}  // namespace

bool NoiseModel::IsNone() const {
  for (const Field& f : kFields) {
    if (this->*f.value != 0.0) return false;
  }
  return true;
}

NoiseModel PaperNoise() {
  NoiseModel n;
  n.com = 0.003;
  n.mass = 0.1;
  n.mu_ground = 0.2;
  n.mu_finger = 0.2;
  n.finger = 0.001;
  n.torque = 0.2;
  return n;
}

NoiseModel ParseNoiseSpec(const std::string& spec) {
  if (Trim(spec).empty()) ThrowInvalidData("--noise: empty noise spec (none, paper, or NAME=VALUE,...)");
  std::vector<std::string> items;
  for (std::size_t begin = 0;;) {
    const std::size_t end = spec.find(',', begin);
    items.push_back(Trim(spec.substr(begin, end == std::string::npos ? std::string::npos : end - begin)));
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  NoiseModel out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string& item = items[i];
    if (i == 0 && (item == "none" || item == "paper")) {  // a base model, then overrides
      if (item == "paper") out = PaperNoise();
      continue;
    }
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos) {
      ThrowInvalidData("--noise: '" + item + "' is not NAME=VALUE (names: com, mass, mu_ground, mu_finger, finger, torque)");
    }
    const std::string name = Trim(item.substr(0, eq)), text = Trim(item.substr(eq + 1));
    const Field* field = nullptr;
    for (const Field& f : kFields) {
      if (name == f.name) field = &f;
    }
    if (!field) {
      ThrowInvalidData("--noise: unknown name '" + name + "' (com, mass, mu_ground, mu_finger, finger, torque)");
    }
    char* stop = nullptr;
    const double value = std::strtod(text.c_str(), &stop);
    if (text.empty() || *stop != '\0' || !std::isfinite(value)) {
      ThrowInvalidData("--noise: " + name + " = '" + text + "' is not a number");
    }
    if (value < 0) ThrowInvalidData("--noise: " + name + " must be >= 0");
    if (field->relative && value >= 1) ThrowInvalidData("--noise: " + name + " is a fraction and must be < 1");
    if (!field->relative && value > kMaxNoiseOffset) {
      char bound[96];
      std::snprintf(bound, sizeof bound, " is an offset and must be at most %g m, got %g", kMaxNoiseOffset, value);
      ThrowInvalidData("--noise: " + name + bound);
    }
    out.*field->value = value;
  }
  return out;
}

std::string NoiseSpec(const NoiseModel& noise) {
  if (noise.IsNone()) return "none";
  std::string out;
  for (const Field& f : kFields) {
    char buffer[64];
    std::snprintf(buffer, sizeof buffer, "%s%s=%.9g", out.empty() ? "" : ",", f.name, noise.*f.value);
    out += buffer;
  }
  return out;
}

Vec2 PlacementTangent(const Plan& plan) {
  if (!plan.waypoints.empty()) {
    if (const PlanContact* c = FindContact(plan.waypoints.front(), Body::kFinger1))
      return Vec2(c->normal.y(), -c->normal.x()).normalized();
  }
  return Vec2(1.0, 0.0);
}

PhysicalPerturbation SampleNoise(const NoiseModel& noise, std::uint64_t seed, int trial, const Vec2& tangent) {
  PhysicalPerturbation p;
  if (noise.IsNone()) return p;
  TrialRandom r(seed, trial);
  // Always draw every value, in a fixed order, so one field's value does not
  // depend on whether another is zero.
  const double com_x = r.Symmetric(), com_y = r.Symmetric(), mass = r.Symmetric(), mu_g = r.Symmetric(),
               mu_f = r.Symmetric(), placement = r.Symmetric();
  p.com_offset = noise.com * Vec2(com_x, com_y);
  p.mass_scale = 1.0 + noise.mass * mass;
  p.mu_ground_scale = 1.0 + noise.mu_ground * mu_g;
  p.mu_finger_scale = 1.0 + noise.mu_finger * mu_f;
  p.finger_offset = noise.finger * placement * tangent;
  p.force_sensing_scale = 1.0 + noise.torque * r.Symmetric();  // drawn last: the others keep their values
  return p;
}

int TrialThreads(int threads, int jobs) {
  if (threads < 0) ThrowInvalidData("the number of threads must be >= 0 (0: one per core)");
  // hardware_concurrency() is 0 when the core count is unknown: then one thread.
  const int wanted = threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency());
  return std::clamp(wanted, 1, std::max(jobs, 1));
}

std::vector<TrialsReport> RunTrialBatches(const std::vector<TrialBatch>& batches, int threads,
                                          const std::function<void(int, int, std::size_t)>& progress) {
  // One job per trial, batch by batch and in trial order within a batch: job j is
  // trial j - first[b] of the batch b with first[b] <= j < first[b + 1].
  std::vector<std::size_t> first{0};
  std::vector<Vec2> tangents;
  for (const TrialBatch& batch : batches) {
    if (batch.trials < 1) ThrowInvalidData("the number of trials must be >= 1");
    if (static_cast<long long>(first.back()) + batch.trials > kMaxTrials) {
      ThrowInvalidData("more than " + std::to_string(kMaxTrials) + " trials in one run");
    }
    tangents.push_back(PlacementTangent(batch.plan));
    first.push_back(first.back() + static_cast<std::size_t>(batch.trials));
  }
  const auto batch_of = [&first](std::size_t j) {
    return static_cast<std::size_t>(std::upper_bound(first.begin(), first.end(), j) - first.begin() - 1);
  };
  const std::size_t count = first.back();
  const int total = static_cast<int>(count);
  const int workers = TrialThreads(threads, total);
  // What the report needs of a trial, no more: 1e6 trials stay under 100 MB. Each job
  // writes only its own slot, so the results do not depend on which thread ran what.
  struct Outcome {
    bool success = false;
    FailureReason reason = FailureReason::kNone;
    double failure_time = -1.0;
    std::uint64_t state_hash = 0;
    std::string message;
  };
  std::vector<Outcome> results(count);
  const auto run = [&](std::size_t j) {
    const std::size_t b = batch_of(j);
    const TrialBatch& batch = batches[b];
    const int trial = static_cast<int>(j - first[b]);
    const PhysicalPerturbation noise = SampleNoise(batch.noise, batch.seed, trial, tangents[b]);
    SimulationResult r = batch.trajectory ? SimulateTrajectory(batch.plan, *batch.trajectory, batch.settings, noise)
                                          : SimulatePlan(batch.plan, batch.settings, noise);
    results[j] = Outcome{r.success, r.reason, r.failure_time, r.state_hash, std::move(r.message)};
  };
  const auto report = [&](int done, std::size_t j) {
    if (progress) progress(done, total, batch_of(j));
  };
  if (workers == 1) {
    for (std::size_t j = 0; j < count; ++j) {
      run(j);
      report(static_cast<int>(j) + 1, j);
    }
  } else {
    RunPool(workers, count, run, report);
  }
  std::vector<TrialsReport> reports(batches.size());
  for (std::size_t b = 0; b < batches.size(); ++b) {
    reports[b].trials = batches[b].trials;
    reports[b].guards = batches[b].settings.guards;
    reports[b].state_hashes.reserve(static_cast<std::size_t>(batches[b].trials));
  }
  for (std::size_t j = 0; j < count; ++j) {
    const std::size_t b = batch_of(j);
    TrialsReport& r = reports[b];
    Outcome& result = results[j];
    if (result.success) {
      ++r.successes;
    } else {
      r.failures.push_back(TrialFailure{static_cast<int>(j - first[b]), result.reason, result.failure_time,
                                        std::move(result.message)});
    }
    r.state_hashes.push_back(result.state_hash);
  }
  return reports;
}

TrialsReport RunTrials(const Plan& plan, int trials, const NoiseModel& noise, std::uint64_t seed,
                       const SimulationSettings& settings, const std::function<void(int, int)>& progress,
                       int threads) {
  if (trials < 1 || trials > kMaxTrials) {
    ThrowInvalidData("the number of trials must be from 1 to " + std::to_string(kMaxTrials));
  }
  std::function<void(int, int, std::size_t)> each;
  if (progress) each = [&progress](int done, int total, std::size_t) { progress(done, total); };
  return RunTrialBatches({TrialBatch{plan, trials, noise, seed, settings, std::nullopt}}, threads, each).front();
}

std::string TrialsJson(const TrialsReport& report) {
  nlohmann::ordered_json failures = nlohmann::ordered_json::array();
  for (const TrialFailure& f : report.failures) {
    failures.push_back({{"trial", f.trial}, {"reason", FailureReasonName(f.reason)}, {"t", f.t}, {"message", f.message}});
  }
  const nlohmann::ordered_json out{
      {"trials", report.trials},
      {"successes", report.successes},
      {"replay", ReplayGuardsName(report.guards)},
      {"failures", failures}};
  return out.dump();
}

}  // namespace tippick
