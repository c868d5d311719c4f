#pragma once
// SIGINT/SIGTERM for the command line: the first signal only sets the stop flag that the long
// computations poll (StopToken), so they end cleanly -- exit 130/143 with one line, unfinished
// outputs not written, temporaries removed. A second signal kills at once (default action).
#include "hopper/common/stop_token.hpp"

namespace hopper::cli {

void install_stop_handlers();
/// The token to put into the options of long computations.
StopToken stop_token();
/// The signal received (SIGINT or SIGTERM), 0 if none.
int stop_signal();
/// "SIGINT" / "SIGTERM".
const char* stop_signal_name();

}  // namespace hopper::cli
