// Checks on the files a command writes, shared by the subcommands.

#include <cstddef>

#include "commands.h"
#include "tippick/io/bench_suite_file.h"
#include "tippick/io/output_file.h"

namespace tippick::cli {

void RefuseOutputOverInput(const std::vector<NamedPath>& outputs, const std::vector<NamedPath>& inputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    const auto& [flag, path] = outputs[i];
    if (path.empty()) continue;
    for (const auto& [input_flag, input] : inputs) {
      if (!input.empty() && SameFile(path, input)) {
        throw CLI::ValidationError(path + ": the output " + flag + " is the input " + input_flag +
                                   "; refusing to overwrite it");
      }
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (!outputs[j].second.empty() && SameFile(path, outputs[j].second)) {
        throw CLI::ValidationError(path + ": the outputs " + outputs[j].first + " and " + flag + " are one file");
      }
    }
  }
}

std::vector<NamedPath> SuiteInputs(const std::string& suite_path, const BenchSuite& suite) {
  std::vector<NamedPath> inputs{{"SUITE", suite_path}};
  for (const BenchCase& c : suite.cases) {
    inputs.push_back({"object of case " + c.name, c.object});
    if (c.scene) inputs.push_back({"scene of case " + c.name, *c.scene});
  }
  return inputs;
}

}  // namespace tippick::cli
