#pragma once
// Writing result files safely (hopper/common/atomic_file.hpp): every file goes to a unique
// temporary and is renamed, so a failed or killed run leaves the old file or the new one;
// output paths are checked before long runs, without creating anything.
#include <string>

namespace hopper::cli {

/// ensure_writable_folder for the option `flag` (InputError "<flag>: ..."). Output folders
/// are created before the work starts (only files are never created early): a folder the
/// process cannot create or write to is then found before any computation.
void ensure_output_folder(const std::string& flag, const std::string& dir);

/// check_output_path(path) for the option `flag`: InputError "<flag>: cannot write ...".
/// An empty path (option not given) passes.
void check_output_option(const std::string& flag, const std::string& path);

/// An output folder option checked before the work, creating nothing: `dir` is a writable
/// folder, or does not exist yet and its parent is one (it is created when written). An empty
/// path (option not given) passes. Throws InputError "<flag>: ...".
void check_output_folder(const std::string& flag, const std::string& dir);

/// Writes `text` to `path` atomically; throws InputError.
void write_text_file(const std::string& path, const std::string& text);

bool stderr_is_terminal();

/// The exit status once stdout is flushed: `status`, or 1 with one error line when a run that
/// succeeded could not write its stdout in full (a full disk, /dev/full).
int flush_stdout(int status);

}  // namespace hopper::cli
