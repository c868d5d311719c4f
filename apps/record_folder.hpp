#pragma once
// The folder of one --run-dir record, claimed for this run alone: a new folder (created with
// its parents) or an existing empty one, never a symbolic link. The claim is the exclusive
// creation of command.json, so of two runs started with the same folder exactly one records
// into it. Every file is created exclusively (O_EXCL | O_NOFOLLOW, relative to the folder's
// descriptor) and replaced only by renaming a new file over it: nothing is written through a
// link planted in the folder.
#include <cstddef>
#include <string>
#include <vector>

namespace hopper::cli {

class RecordFolder {
 public:
  /// Claims `dir`; throws InputError "--run-dir: ..." when it is not a new or empty folder.
  explicit RecordFolder(const std::string& dir);
  ~RecordFolder();
  RecordFolder(const RecordFolder&) = delete;
  RecordFolder& operator=(const RecordFolder&) = delete;

  /// Creates the file `name` in the folder exclusively and returns its descriptor (the
  /// caller closes it). Throws InputError.
  int create(const std::string& name);
  /// Replaces (or creates) `name` by a new file holding `text`. Throws InputError.
  void replace(const std::string& name, const std::string& text);
  /// Removes the files created here, and the folder if the claim created it: what a record
  /// that could not start leaves (its parents stay, empty folders).
  void remove();

  std::string path(const std::string& name) const { return dir_ + "/" + name; }

 private:
  std::string dir_;
  int fd_ = -1;
  bool made_ = false;
  std::vector<std::string> created_;
};

/// Writes all of `text` to `fd`; false (errno set) on a failed write.
bool write_all(int fd, const char* text, std::size_t n);

}  // namespace hopper::cli
