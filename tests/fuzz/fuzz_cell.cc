// libFuzzer harness for the cell-file reader: any input must either load or throw
// tippick::InputError; a crash, hang, leak or other exception is a bug.

#include <cstddef>
#include <cstdint>
#include <string>

#include "tippick/errors.h"
#include "tippick/io/cell_file.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    tippick::ParseCellYaml(text, "fuzz.yaml");
  } catch (const tippick::InputError&) {
  }
  return 0;
}
