#pragma once
// How a command describes itself, written once beside its request for every front end: the
// CLI lists `brief` in `hopper --help` and prints `summary` under its options; Python's
// docstring is the signature (from the field table), `summary`, the parameters (from the
// table) and `returns`.
namespace hopper {

struct CommandDoc {
  const char* name;     ///< "basin": the CLI subcommand and the Python function
  const char* brief;    ///< one line, lower case, no full stop
  const char* summary;  ///< what it computes and from what, in a few sentences
  const char* returns;  ///< what a result holds: its report's keys and its tables (units)
  /// The CLI command a Python function of another name runs as ("ga --objectives"); "": name.
  const char* cli = "";
};

}  // namespace hopper
