#include "tippick/hardware/execution.h"

namespace tippick {

const char* ToString(ExecutionOutcome outcome) {
  switch (outcome) {
    case ExecutionOutcome::kDone: return "done";
    case ExecutionOutcome::kAborted: return "aborted";
    case ExecutionOutcome::kNotResponding: return "not responding";
    case ExecutionOutcome::kIoError: return "I/O error";
    case ExecutionOutcome::kInterrupted: return "interrupted";
  }
  return "unknown";
}

}  // namespace tippick
