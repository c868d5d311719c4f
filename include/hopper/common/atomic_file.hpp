#pragma once
// Writing a result file so that it is never seen torn: the bytes go to a temporary with a
// unique name in the target's folder (mkstemp, so two runs never share it), are flushed to
// disk (fsync) and only then renamed over the target. A kill leaves the old file or the new
// one; the temporary is removed on every failure path that runs destructors (exceptions,
// SIGINT/SIGTERM handled by the caller); only SIGKILL or a crash can leave it behind, as
// "<name>.tmp.XXXXXX" beside the target. A target that is a character device or a named pipe
// (/dev/null, a terminal, a FIFO another program reads) has no file to replace: it is opened
// and written directly.
#include <memory>
#include <ostream>
#include <string>
#include <vector>

namespace hopper {

/// Checks, without creating anything, that `path` can be written as a file: it is not a
/// directory or another non-regular file (character devices and named pipes are accepted),
/// and its folder exists and is writable. Throws
/// InputError saying what is wrong with `path`.
void check_output_path(const std::string& path);

/// Creates the folder `dir` (and its parents) if needed and checks it is writable; throws
/// InputError "output folder '<dir>' cannot be created or is not writable".
void ensure_writable_folder(const std::string& dir);

/// A file being written: stream() into it, then commit(). Destroying it uncommitted removes
/// the temporary and leaves the target untouched.
class AtomicFile {
 public:
  /// Creates the temporary beside `path` (a symbolic link is followed: its target is
  /// replaced). Throws InputError when that is impossible.
  explicit AtomicFile(const std::string& path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  AtomicFile(AtomicFile&&) noexcept;
  AtomicFile& operator=(AtomicFile&&) = delete;

  std::ostream& stream();
  /// Flushes and fsyncs the temporary (it stays under its temporary name). Throws InputError
  /// on a write error (e.g. the disk is full). Idempotent.
  void finish();
  /// finish(), then renames the temporary over the target. Throws InputError.
  void commit();

  const std::string& path() const;       ///< the target as given
  const std::string& temp_path() const;  ///< the temporary ("" once committed)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Writes `contents` to `path` through an AtomicFile.
void write_file_atomically(const std::string& path, const std::string& contents);

/// Commits several finished files in sequence: all are written and fsynced first, so a
/// failure before the renames leaves every target old; SIGINT and SIGTERM are blocked during
/// the renames. Only a SIGKILL between two renames can leave some targets new and some old
/// (each complete) and the remaining temporaries behind.
void commit_all(std::vector<AtomicFile>& files);

}  // namespace hopper
