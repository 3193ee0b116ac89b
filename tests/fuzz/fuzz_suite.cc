// libFuzzer harness for the suite-file reader and the up-front check of its cases:
// any input must either load or throw tippick::InputError; a crash, hang, leak or
// other exception is a bug. The suite "lives" in the bundled data's benchmarks folder,
// so its cases can name real object and scene files (../objects/cylinder.yaml).

#include <cstddef>
#include <cstdint>
#include <string>

#include "tippick/errors.h"
#include "tippick/io/bench_suite_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const tippick::SurfaceTable surfaces = {{"rubber", 0.9}, {"mdf", 0.4}};
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const tippick::BenchSuite suite = tippick::ParseBenchSuiteYaml(text, TIPPICK_SOURCE_DATA_DIR "/benchmarks/fuzz.yaml");
    tippick::LoadBenchCases(suite, surfaces);
  } catch (const tippick::InputError&) {
  }
  return 0;
}
