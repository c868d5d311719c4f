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

/// True when the file at `path` already says what `text` says, provenance aside: for a JSON
/// document, equal without its top-level "provenance" member; for other text, equal without
/// the lines that begin with `provenance_prefix` (when not empty). Rewriting such a file would
/// change only the commit and time it names, and mark a checkout modified after a rerun of
/// the main job whose values did not change. A missing or unreadable file is not the same.
bool same_apart_from_provenance(const std::string& path, const std::string& text,
                                const std::string& provenance_prefix = "");

/// Writes `text` to `path` atomically; throws InputError.
void write_text_file(const std::string& path, const std::string& text);

bool stderr_is_terminal();

}  // namespace hopper::cli
