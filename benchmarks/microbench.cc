// tippick_microbench: Google Benchmark micro-benchmarks of the library's hot paths.
// The benchmarks live in *_bench.cc next to this file; benchmarks/run.sh runs them
// and writes benchmarks/results/<machine>-<date>.csv.

#include <benchmark/benchmark.h>

#include "bench_util.h"
#include "tippick/planning/ompl_planner.h"

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
#ifdef TIPPICK_BENCH_COMPILER
  benchmark::AddCustomContext("compiler", TIPPICK_BENCH_COMPILER);
#endif
#ifdef TIPPICK_BENCH_FLAGS
  benchmark::AddCustomContext("flags", TIPPICK_BENCH_FLAGS);
#endif
  tippick::SetOmplConsole(false);  // OMPL's per-plan info lines would drown the table
  tippick::bench::RegisterBundledPlanBenchmarks();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
