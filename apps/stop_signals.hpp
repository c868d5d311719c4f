#pragma once
// SIGINT/SIGTERM for the command line (the flag they set is hopper/common/interrupt.hpp):
// the first signal only sets the flag that the long computations poll (hopper::Interrupt), so
// they end cleanly -- exit 130/143 with one line, unfinished outputs not written, temporaries
// removed. A second signal kills at once (default action).
#include <stdexcept>
#include <string>

#include "hopper/common/interrupt.hpp"
#include "hopper/common/termination.hpp"

namespace hopper::cli {

/// A run stopped on request (hopper/common/interrupt.hpp); main() turns it into exit
/// 128 + signal and one line.
using hopper::Interrupted;

void install_stop_handlers();
/// The flag to put into the options of long computations.
Interrupt interrupt_flag();
/// Throws Interrupted with the result's message if it ended Termination::interrupted.
void throw_if_interrupted(const Outcome& result);
/// The signal received (SIGINT or SIGTERM), 0 if none.
int stop_signal();
/// "SIGINT" / "SIGTERM".
const char* stop_signal_name();

}  // namespace hopper::cli
