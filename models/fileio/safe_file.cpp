#include "fileio/safe_file.h"

#include <cerrno>
#include <csignal>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>

namespace lensvp::fileio {

namespace {

// The temporary files being written, for remove_pending_temporary() (a signal handler): a
// few slots, one per output of a command in progress (the stats, the traces).
constexpr int kPendingSlots = 8;
char g_pending[kPendingSlots][4096];
volatile std::sig_atomic_t g_has_pending[kPendingSlots] = {};

// Takes a free slot for `temp` (-1: none free or the name too long; it is then not removed
// by a signal handler, only left behind).
int set_pending(const std::string& temp) {
  if (temp.size() >= sizeof g_pending[0]) return -1;
  for (int i = 0; i < kPendingSlots; ++i)
    if (!g_has_pending[i]) {
      std::memcpy(g_pending[i], temp.c_str(), temp.size() + 1);
      g_has_pending[i] = 1;
      return i;
    }
  return -1;
}

void clear_pending(int& slot) {
  if (slot >= 0) g_has_pending[slot] = 0;
  slot = -1;
}

// strerror, lower-case as the tool's messages are ("no such file or directory").
std::string reason(int err) {
  std::string r = std::strerror(err);
  if (!r.empty() && r[0] >= 'A' && r[0] <= 'Z') r[0] = char(r[0] - 'A' + 'a');
  return r;
}

std::runtime_error write_error(const std::string& path, int err) {
  return std::runtime_error("cannot write '" + path + "': " + reason(err ? err : EIO));
}

// A FIFO, a socket or a block device where a file is read: a FIFO would block until a
// writer came (for ever, from a script).
std::invalid_argument not_a_file(const std::string& what, const std::string& path) {
  return std::invalid_argument(what + " '" + path +
                               "' is not a regular file (a FIFO, socket or block device; allowed: a file, or a "
                               "character device such as /dev/stdin)");
}

std::string directory_of(const std::string& path) {
  const auto slash = path.rfind('/');
  if (slash == std::string::npos) return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

std::string base_of(const std::string& path) {
  const auto slash = path.rfind('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace

OutputFile::OutputFile(std::string path) : path_(std::move(path)) {
  struct stat st {};
  const bool in_place = ::stat(path_.c_str(), &st) == 0 && !S_ISREG(st.st_mode);
  if (in_place) {
    if (S_ISDIR(st.st_mode)) throw std::runtime_error("cannot write '" + path_ + "': it is a directory");
    out_.open(path_, std::ios::binary | std::ios::trunc);
    if (!out_) throw write_error(path_, errno);
    return;
  }
  std::string templ = directory_of(path_) + "/." + base_of(path_) + ".tmpXXXXXX";
  const int fd = ::mkstemp(templ.data());
  if (fd < 0) throw write_error(path_, errno);
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  ::close(fd);
  temp_ = templ;
  slot_ = set_pending(temp_);
  out_.open(temp_, std::ios::binary | std::ios::trunc);
  if (!out_) {
    const int err = errno;
    ::unlink(temp_.c_str());
    clear_pending(slot_);
    throw write_error(path_, err);
  }
}

OutputFile::~OutputFile() {
  if (done_) return;
  out_.close();
  if (!temp_.empty()) {
    ::unlink(temp_.c_str());
    clear_pending(slot_);
  }
}

void OutputFile::commit() {
  if (!finished_) finish();
  if (!temp_.empty()) {
    if (::rename(temp_.c_str(), path_.c_str()) != 0) {
      const int err = errno;
      ::unlink(temp_.c_str());
      clear_pending(slot_);
      done_ = true;
      throw write_error(path_, err);
    }
    clear_pending(slot_);
  }
  done_ = true;
}

void OutputFile::finish() {
  errno = 0;
  out_.flush();
  int err = errno;
  const bool wrote = bool(out_);
  out_.close();
  if (!err) err = errno;
  if (!wrote || out_.fail()) {
    if (!temp_.empty()) ::unlink(temp_.c_str()), clear_pending(slot_);
    done_ = true;
    throw write_error(path_, err);
  }
  finished_ = true;
}

void write_file(const std::string& path, const void* data, std::size_t size) {
  // POSIX calls, so that the reason (errno) of a failed write or close is the real one.
  struct stat st {};
  const bool in_place = ::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode);
  if (in_place && S_ISDIR(st.st_mode)) throw std::runtime_error("cannot write '" + path + "': it is a directory");
  std::string temp;
  int fd, slot = -1;
  if (in_place) {
    fd = ::open(path.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
  } else {
    temp = directory_of(path) + "/." + base_of(path) + ".tmpXXXXXX";
    fd = ::mkstemp(temp.data());
    if (fd >= 0) {
      slot = set_pending(temp);
      const mode_t mask = ::umask(0);
      ::umask(mask);
      ::fchmod(fd, 0666 & ~mask);
    }
  }
  if (fd < 0) throw write_error(path, errno);
  const auto fail = [&](int err) {
    ::close(fd);
    if (!temp.empty()) ::unlink(temp.c_str()), clear_pending(slot);
    return write_error(path, err);
  };
  const char* p = static_cast<const char*>(data);
  for (std::size_t left = size; left > 0;) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) throw fail(n < 0 ? errno : ENOSPC);
    p += n, left -= std::size_t(n);
  }
  if (::close(fd) != 0) {
    const int err = errno;
    if (!temp.empty()) ::unlink(temp.c_str()), clear_pending(slot);
    throw write_error(path, err);
  }
  if (!temp.empty()) {
    if (::rename(temp.c_str(), path.c_str()) != 0) {
      const int err = errno;
      ::unlink(temp.c_str());
      clear_pending(slot);
      throw write_error(path, err);
    }
    clear_pending(slot);
  }
}

ForeignOutput::ForeignOutput(std::string path, const std::string& suffix) : path_(std::move(path)) {
  struct stat st {};
  if (::stat(path_.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) {
    if (S_ISDIR(st.st_mode)) throw std::runtime_error("cannot write '" + path_ + "': it is a directory");
    write_path_ = path_;  // a device or a FIFO: in place
    return;
  }
  std::string templ = directory_of(path_) + "/." + base_of(path_) + ".tmpXXXXXX" + suffix;
  const int fd = ::mkstemps(templ.data(), int(suffix.size()));
  if (fd < 0) throw write_error(path_, errno);
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  ::close(fd);
  temp_ = write_path_ = templ;
  slot_ = set_pending(temp_);
}

ForeignOutput::~ForeignOutput() {
  if (done_ || temp_.empty()) return;
  ::unlink(temp_.c_str());
  clear_pending(slot_);
}

void ForeignOutput::commit() {
  done_ = true;
  if (temp_.empty()) return;
  // The writer's own errors are not ours to see: one more byte at the end must still go (a full
  // disk, a file-size limit refuse it), then the file is as the writer left it.
  struct stat st {};
  const int fd = ::open(temp_.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  int err = fd < 0 || ::fstat(fd, &st) != 0 ? errno : 0;
  if (!err) {
    ssize_t n;
    do n = ::write(fd, "\n", 1);
    while (n < 0 && errno == EINTR);
    if (n != 1) err = n < 0 ? errno : ENOSPC;
    else if (::ftruncate(fd, st.st_size) != 0) err = errno;
  }
  if (fd >= 0 && ::close(fd) != 0 && !err) err = errno;
  if (!err && ::rename(temp_.c_str(), path_.c_str()) != 0) err = errno;
  if (err) {
    ::unlink(temp_.c_str());
    clear_pending(slot_);
    throw write_error(path_, err);
  }
  clear_pending(slot_);
}

void write_file(const std::string& path, const std::string& data) { write_file(path, data.data(), data.size()); }

void remove_pending_temporary() noexcept {
  for (int i = 0; i < kPendingSlots; ++i)
    if (g_has_pending[i]) ::unlink(g_pending[i]);
}

std::string read_bounded(const std::string& path, const std::string& what, std::size_t max_bytes) {
  struct stat st {};
  if (path.empty()) throw std::invalid_argument(what + ": empty file name");
  if (::stat(path.c_str(), &st) != 0)
    throw std::invalid_argument(what + " '" + path + "': " + reason(errno));
  if (S_ISDIR(st.st_mode)) throw std::invalid_argument(what + " '" + path + "' is a directory, not a file");
  if (!S_ISREG(st.st_mode) && !S_ISCHR(st.st_mode)) throw not_a_file(what, path);
  const auto limit = [&] {
    return std::invalid_argument(what + " '" + path + "' is larger than " + std::to_string(max_bytes) +
                                 " bytes (the limit for a " + what + ")");
  };
  if (S_ISREG(st.st_mode) && std::size_t(st.st_size) > max_bytes) throw limit();
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw std::invalid_argument(what + " '" + path + "': " + reason(errno));
  std::string text;
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      throw std::invalid_argument(what + " '" + path + "': " + reason(err));
    }
    if (n == 0) break;
    if (text.size() + std::size_t(n) > max_bytes) {
      ::close(fd);
      throw limit();
    }
    text.append(buf, std::size_t(n));
  }
  ::close(fd);
  return text;
}

LineReader::LineReader(const std::string& path, const std::string& what, std::size_t max_bytes, std::size_t max_line)
    : path_(path), what_(what), max_bytes_(max_bytes), max_line_(max_line) {
  struct stat st {};
  if (path.empty()) throw std::invalid_argument(what + ": empty file name");
  if (::stat(path.c_str(), &st) != 0) throw std::invalid_argument(what + " '" + path + "': " + reason(errno));
  if (S_ISDIR(st.st_mode)) throw std::invalid_argument(what + " '" + path + "' is a directory, not a file");
  if (!S_ISREG(st.st_mode) && !S_ISCHR(st.st_mode)) throw not_a_file(what, path);
  if (S_ISREG(st.st_mode) && std::size_t(st.st_size) > max_bytes) throw too_big();
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) throw std::invalid_argument(what + " '" + path + "': " + reason(errno));
}

LineReader::~LineReader() {
  if (fd_ >= 0) ::close(fd_);
}

std::invalid_argument LineReader::too_big() const {
  return std::invalid_argument(what_ + " '" + path_ + "' is larger than " + std::to_string(max_bytes_) +
                               " bytes (the limit for a " + what_ + ")");
}

bool LineReader::next(std::string& line) {
  line.clear();
  bool any = false;
  for (;;) {
    if (pos_ == buf_.size()) {
      if (eof_) break;
      buf_.resize(65536);
      ssize_t n;
      do n = ::read(fd_, buf_.data(), buf_.size());
      while (n < 0 && errno == EINTR);
      if (n < 0) throw std::invalid_argument(what_ + " '" + path_ + "': " + reason(errno));
      buf_.resize(std::size_t(n));
      pos_ = 0;
      read_ += std::size_t(n);
      if (read_ > max_bytes_) throw too_big();
      if (n == 0) {
        eof_ = true;
        break;
      }
    }
    any = true;
    const auto nl = buf_.find('\n', pos_);
    const std::size_t end = nl == std::string::npos ? buf_.size() : nl;
    line.append(buf_, pos_, end - pos_);
    if (line.size() > max_line_ + 1)
      throw std::invalid_argument(path_ + ":" + std::to_string(line_no_ + 1) + ": line longer than " +
                                  std::to_string(max_line_) + " characters");
    pos_ = nl == std::string::npos ? end : end + 1;
    if (nl != std::string::npos) break;
  }
  if (!any) return false;
  ++line_no_;
  if (!line.empty() && line.back() == '\r') line.pop_back();
  if (line.size() > max_line_)
    throw std::invalid_argument(path_ + ":" + std::to_string(line_no_) + ": line longer than " +
                                std::to_string(max_line_) + " characters");
  return true;
}

}  // namespace lensvp::fileio
