#pragma once
// The progress display under the name apps/cmd_sweep.cpp uses (see progress.hpp).
#include "progress.hpp"

namespace hopper::cli {
using ProgressBar = Progress;
}  // namespace hopper::cli
