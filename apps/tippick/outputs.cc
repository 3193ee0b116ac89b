// Checks on the files a command writes, shared by the subcommands.

#include <cstddef>

#include "commands.h"
#include "tippick/io/bench_suite_file.h"
#include "tippick/io/output_file.h"
#include "tippick/planning/problem.h"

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

std::vector<NamedPath> SuiteInputs(const std::string& suite_path, const BenchSuite& suite,
                                   const std::vector<PlanningProblem>& problems) {
  std::vector<NamedPath> inputs{{"SUITE", suite_path}};
  for (std::size_t k = 0; k < suite.cases.size(); ++k) {
    const BenchCase& c = suite.cases[k];
    inputs.push_back({"object of case " + c.name, c.object});
    if (c.scene) inputs.push_back({"scene of case " + c.name, *c.scene});
    if (k < problems.size()) inputs.push_back({"mesh of case " + c.name, problems[k].object.mesh_file});
  }
  return inputs;
}

}  // namespace tippick::cli
