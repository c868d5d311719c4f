#include "hopper/common/atomic_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <streambuf>
#include <vector>

#include "hopper/common/errors.hpp"
#include "hopper/common/message_text.hpp"

namespace hopper {
namespace {

std::string folder_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

/// Length of ".tmp.XXXXXX", added to a target's name for its temporary.
constexpr std::size_t kTemporarySuffix = 11;

std::string name_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string reason(int err) { return std::strerror(err); }

/// The process umask, read without changing it (umask() would race with other threads).
mode_t current_umask() {
  std::ifstream status("/proc/self/status");
  std::string key;
  while (status >> key) {
    if (key == "Umask:") {
      unsigned mask = 022;
      status >> std::oct >> mask;
      return static_cast<mode_t>(mask & 0777);
    }
  }
  return 022;
}

/// Writes a stream to a file descriptor through a buffer; remembers the first error.
class FdBuffer : public std::streambuf {
 public:
  explicit FdBuffer(int fd) : fd_(fd), buffer_(1 << 16) {
    setp(buffer_.data(), buffer_.data() + buffer_.size());
  }
  int error() const { return error_; }

 protected:
  int_type overflow(int_type c) override {
    if (!drain()) return traits_type::eof();
    if (!traits_type::eq_int_type(c, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(c);
      pbump(1);
    }
    return traits_type::not_eof(c);
  }
  int sync() override { return drain() ? 0 : -1; }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    if (n <= epptr() - pptr()) {
      std::memcpy(pptr(), s, static_cast<std::size_t>(n));
      pbump(static_cast<int>(n));
      return n;
    }
    if (!drain() || !write_all(s, static_cast<std::size_t>(n))) return 0;
    return n;
  }

 private:
  bool drain() {
    const std::size_t n = static_cast<std::size_t>(pptr() - pbase());
    setp(buffer_.data(), buffer_.data() + buffer_.size());
    return write_all(buffer_.data(), n);
  }
  bool write_all(const char* p, std::size_t n) {
    if (error_) return false;
    while (n > 0) {
      const ssize_t w = ::write(fd_, p, n);
      if (w < 0) {
        if (errno == EINTR) continue;
        error_ = errno;
        return false;
      }
      p += w;
      n -= static_cast<std::size_t>(w);
    }
    return true;
  }

  int fd_;
  std::vector<char> buffer_;
  int error_ = 0;
};

/// Blocks SIGINT and SIGTERM for its lifetime (they are delivered afterwards).
class SignalBlock {
 public:
  SignalBlock() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set, &old_);
  }
  ~SignalBlock() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
  SignalBlock(const SignalBlock&) = delete;
  SignalBlock& operator=(const SignalBlock&) = delete;

 private:
  sigset_t old_;
};

/// A character device (/dev/null, a terminal) or a named pipe: there is no file to replace,
/// so such a target is opened and written as it is (there is nothing torn to protect).
bool is_stream_target(const struct stat& st) { return S_ISCHR(st.st_mode) || S_ISFIFO(st.st_mode); }

bool is_stream_target(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && is_stream_target(st);
}

}  // namespace

void check_output_path(const std::string& path) {
  if (path.empty()) throw InputError("no output file name given");
  const std::string shown = quote_input(path);
  if (path.back() == '/') throw InputError("cannot write " + shown + ": it names a folder");
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw InputError("cannot write " + shown + ": it is a folder");
    if (is_stream_target(st)) return;  // /dev/null, a terminal, a named pipe: written directly
    if (!S_ISREG(st.st_mode))
      throw InputError("cannot write " + shown + ": it exists and is not a regular file");
  }
  const std::string dir = folder_of(path);
  if (::stat(dir.c_str(), &st) != 0)
    throw InputError("cannot write " + shown + ": folder " + quote_input(dir) + " " +
                     (errno == ENOENT ? std::string("does not exist") : reason(errno)));
  if (!S_ISDIR(st.st_mode))
    throw InputError("cannot write " + shown + ": " + quote_input(dir) + " is not a folder");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw InputError("cannot write " + shown + ": folder " + quote_input(dir) +
                     " is not writable (" + reason(errno) + ")");
  // The temporary beside the target adds ".tmp.XXXXXX" to its name.
  const long name_max = ::pathconf(dir.c_str(), _PC_NAME_MAX);
  const std::size_t limit = name_max > 0 ? static_cast<std::size_t>(name_max) : 255;
  if (name_of(path).size() + kTemporarySuffix > limit)
    throw InputError(
        "cannot write " + shown + ": the file name has " + std::to_string(name_of(path).size()) +
        " bytes, at most " + std::to_string(limit - kTemporarySuffix) +
        " are possible (the temporary beside it adds " + std::to_string(kTemporarySuffix) + ")");
  // access() grants root everything, while a file system may still refuse (/proc, a read-only
  // mount): create the temporary's name once and remove it again.
  std::string probe = dir + "/" + name_of(path) + ".tmp.XXXXXX";
  const int fd = ::mkstemp(probe.data());
  if (fd < 0) throw InputError("cannot write " + shown + ": " + reason(errno));
  ::close(fd);
  ::unlink(probe.c_str());
}

struct AtomicFile::Impl {
  std::string path, target, temp;
  int fd = -1;
  std::unique_ptr<FdBuffer> buffer;
  std::unique_ptr<std::ostream> stream;
  bool finished = false;
  bool direct = false;  ///< a stream target (is_stream_target): no temporary, no rename

  ~Impl() {
    if (fd >= 0) ::close(fd);
    if (!temp.empty()) ::unlink(temp.c_str());
  }
  [[noreturn]] void fail(const std::string& what, int err) {
    if (fd >= 0) ::close(fd);
    fd = -1;
    if (!temp.empty()) ::unlink(temp.c_str());
    temp.clear();
    throw InputError(what + " " + quote_input(path) + ": " + reason(err));
  }
};

AtomicFile::AtomicFile(const std::string& path) : impl_(std::make_unique<Impl>()) {
  check_output_path(path);
  Impl& f = *impl_;
  f.path = path;
  f.target = path;
  if (is_stream_target(path)) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
    if (fd < 0) f.fail("cannot open", errno);
    f.fd = fd;
    f.direct = true;
    f.buffer = std::make_unique<FdBuffer>(fd);
    f.stream = std::make_unique<std::ostream>(f.buffer.get());
    return;
  }
  std::error_code ec;
  if (std::filesystem::is_symlink(path, ec)) {
    const auto resolved = std::filesystem::canonical(path, ec);
    if (!ec) f.target = resolved.string();
  }
  std::string pattern = folder_of(f.target) + "/" + name_of(f.target) + ".tmp.XXXXXX";
  const int fd = ::mkstemp(pattern.data());
  if (fd < 0) f.fail("cannot create a temporary file beside", errno);
  f.fd = fd;
  f.temp = pattern;
  ::fchmod(fd, 0666 & ~current_umask());  // mkstemp makes it 0600; give it a normal file's mode
  f.buffer = std::make_unique<FdBuffer>(fd);
  f.stream = std::make_unique<std::ostream>(f.buffer.get());
}

AtomicFile::~AtomicFile() = default;
AtomicFile::AtomicFile(AtomicFile&&) noexcept = default;

std::ostream& AtomicFile::stream() { return *impl_->stream; }

void AtomicFile::finish() {
  Impl& f = *impl_;
  if (f.finished) return;
  if (f.fd < 0) throw InputError("writing " + quote_input(f.path) + " failed earlier");
  f.stream->flush();
  if (f.buffer->error()) f.fail("cannot write", f.buffer->error());
  if (!*f.stream) f.fail("cannot write", EIO);
  if (!f.direct && ::fsync(f.fd) != 0) f.fail("cannot write", errno);
  if (::close(f.fd) != 0) {
    f.fd = -1;
    f.fail("cannot write", errno);
  }
  f.fd = -1;
  f.finished = true;
}

void AtomicFile::commit() {
  finish();
  Impl& f = *impl_;
  if (f.temp.empty()) return;  // already committed
  if (::rename(f.temp.c_str(), f.target.c_str()) != 0) f.fail("cannot replace", errno);
  f.temp.clear();
  // Make the rename itself durable (best effort: some file systems refuse fsync on folders).
  const int dir = ::open(folder_of(f.target).c_str(), O_RDONLY | O_DIRECTORY);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

const std::string& AtomicFile::path() const { return impl_->path; }
const std::string& AtomicFile::temp_path() const { return impl_->temp; }

void write_file_atomically(const std::string& path, const std::string& contents) {
  AtomicFile f(path);
  f.stream().write(contents.data(), static_cast<std::streamsize>(contents.size()));
  f.commit();
}

void commit_all(std::vector<AtomicFile>& files) {
  for (auto& f : files) f.finish();
  const SignalBlock block;
  for (auto& f : files) f.commit();
}

void ensure_writable_folder(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir) || access(dir.c_str(), W_OK) != 0)
    throw InputError("output folder " + quote_input(dir) + " cannot be created or is not writable");
}

}  // namespace hopper
