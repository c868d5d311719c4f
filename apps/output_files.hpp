#pragma once
// Writing result files safely: every file is written to a temporary name and renamed, so a
// failed run leaves nothing half-written; output folders are checked before long runs.
#include <string>

namespace hopper::cli {

/// Creates `dir` (and parents) if needed and checks it is writable; throws InputError.
void ensure_writable_folder(const std::string& dir);

/// Writes `text` to `path` atomically (temporary file + rename); throws InputError.
void write_text_file(const std::string& path, const std::string& text);

bool stderr_is_terminal();

}  // namespace hopper::cli
