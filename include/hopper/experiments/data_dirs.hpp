#pragma once
// Where the committed data -- the baselines (activations/) and the Pareto fronts (fronts/) --
// is found, so that a command gives the same answer from whatever folder it runs in. One
// order for every command and for Python:
//   1. the folder given explicitly (--activations-dir, --fronts-dir, seeds_dir=...), alone;
//   2. $HOPPER_DATA/<kind> when HOPPER_DATA is set (an error if that folder is missing);
//   3. ./results/<kind> (a checkout, or a folder where `hopper baselines` wrote);
//   4. <package data>/<kind> when set_package_data_dir() was called: the Python package
//      installed by pip sets its hopper/data folder at import (hopper/__init__.py);
//   5. <executable>/../share/hopper/<kind>, then <install prefix>/share/hopper/<kind>
//      (`cmake --install` puts the committed baselines and fronts there);
//   6. <source tree>/results/<kind> of the checkout the tool was built from.
// The first folder that exists is used as a whole (never a file from one and a file from
// another), and outputs record which one it was.
#include <string>
#include <vector>

namespace hopper {

enum class DataKind { activations, fronts };

/// "activations" or "fronts".
std::string to_string(DataKind kind);

/// The folder a command writes new data of `kind` to by default: results/<kind>.
std::string local_data_dir(DataKind kind);

/// The data folder installed with the library's front end (step 4 above): the Python
/// package calls it with its hopper/data folder; "" (the default, and the CLI's) drops the
/// step. Process-wide and thread-safe.
void set_package_data_dir(const std::string& dir);

/// The folder set_package_data_dir() set ("" when none).
std::string package_data_dir();

/// The candidate folders of steps 2-6 above, in order (existing or not).
std::vector<std::string> data_dir_candidates(DataKind kind);

/// The folder to read data of `kind` from: `explicit_dir` when not empty, else the first
/// existing candidate, else local_data_dir(kind) (so that an error names the usual place).
/// Throws InputError when HOPPER_DATA is set but holds no <kind> folder.
std::string find_data_dir(DataKind kind, const std::string& explicit_dir = "");

/// One line for --help and docstrings: the lookup order of `kind`.
std::string data_lookup_help(DataKind kind);

}  // namespace hopper
