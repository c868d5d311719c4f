#pragma once
// The progress display under the name apps/cmd_lim.cpp uses (see progress.hpp).
#include "progress.hpp"

namespace hopper::cli {
using ThrottledProgress = Progress;
}  // namespace hopper::cli
