#include "record_folder.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"
#include "output_files.hpp"

namespace hopper::cli {
namespace {

const char* const kClaim = "command.json";

[[noreturn]] void refuse(const std::string& dir, const std::string& why) {
  throw InputError("--run-dir: " + quote_input(dir) + " " + why);
}

std::string without_trailing_slashes(std::string dir) {
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  return dir;
}

/// The names in the folder open as `fd` other than "." and ".."; -1 if it cannot be listed.
long entries(int fd, bool& has_claim) {
  const int copy = ::dup(fd);
  DIR* d = copy < 0 ? nullptr : ::fdopendir(copy);
  if (!d) {
    if (copy >= 0) ::close(copy);
    return -1;
  }
  long n = 0;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name == "." || name == "..") continue;
    has_claim = has_claim || name == kClaim;
    ++n;
  }
  ::closedir(d);
  return n;
}

}  // namespace

bool write_all(int fd, const char* text, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, text, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) {
      if (w == 0) errno = EIO;
      return false;
    }
    text += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

RecordFolder::RecordFolder(const std::string& dir) : dir_(without_trailing_slashes(dir)) {
  const auto slash = dir_.find_last_of('/');
  if (slash != std::string::npos && slash > 0)
    ensure_output_folder("--run-dir", dir_.substr(0, slash));
  made_ = ::mkdir(dir_.c_str(), 0777) == 0;
  if (!made_ && errno != EEXIST)
    refuse(dir_, std::string("cannot be created: ") + std::strerror(errno));
  struct stat st {};
  if (::lstat(dir_.c_str(), &st) != 0)
    refuse(dir_, std::string("cannot be read: ") + std::strerror(errno));
  if (S_ISLNK(st.st_mode))
    refuse(dir_, "is a symbolic link (a record goes into a new or empty folder)");
  if (!S_ISDIR(st.st_mode)) refuse(dir_, "exists and is not a folder");
  fd_ = ::open(dir_.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd_ < 0) refuse(dir_, std::string("cannot be opened: ") + std::strerror(errno));
  bool has_claim = false;
  const long n = entries(fd_, has_claim);
  if (n < 0) refuse(dir_, std::string("cannot be listed: ") + std::strerror(errno));
  const char* recorded = "already holds a recorded run (command.json); choose a new folder";
  if (has_claim) refuse(dir_, recorded);
  if (n > 0) refuse(dir_, "is not empty (a record goes into a new or empty folder)");
  const int claim =
      ::openat(fd_, kClaim, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (claim < 0) {
    if (errno == EEXIST) refuse(dir_, recorded);  // another run claimed it a moment ago
    refuse(dir_, std::string("cannot be written: ") + std::strerror(errno));
  }
  ::close(claim);
  created_.push_back(kClaim);
}

RecordFolder::~RecordFolder() {
  if (fd_ >= 0) ::close(fd_);
}

int RecordFolder::create(const std::string& name) {
  const int fd =
      ::openat(fd_, name.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0)
    throw InputError("--run-dir: cannot create " + quote_input(path(name)) + ": " +
                     std::strerror(errno));
  created_.push_back(name);
  return fd;
}

void RecordFolder::replace(const std::string& name, const std::string& text) {
  const std::string temp = "." + name + ".tmp";
  ::unlinkat(fd_, temp.c_str(), 0);  // ours: the folder was empty when claimed
  const int fd = create(temp);
  const bool ok = write_all(fd, text.data(), text.size()) && ::fsync(fd) == 0;
  const int err = errno;
  ::close(fd);
  if (!ok || ::renameat(fd_, temp.c_str(), fd_, name.c_str()) != 0) {
    const int why = ok ? errno : err;
    ::unlinkat(fd_, temp.c_str(), 0);
    throw InputError("--run-dir: cannot write " + quote_input(path(name)) + ": " +
                     std::strerror(why));
  }
  created_.push_back(name);
}

void RecordFolder::remove() {
  for (const std::string& name : created_) ::unlinkat(fd_, name.c_str(), 0);
  created_.clear();
  if (made_) ::rmdir(dir_.c_str());
}

}  // namespace hopper::cli
