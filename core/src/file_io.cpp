#include "qplan/file_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <ostream>
#include <streambuf>
#include <vector>

#include "qplan/errors.hpp"

namespace qplan {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void inputError(InputKind kind, const std::string& message) {
  if (kind == InputKind::Config) throw ConfigError(message);
  throw FileFormatError(message);
}

std::string sizeText(std::uintmax_t bytes) {
  if (bytes >= (std::uintmax_t{1} << 20) && bytes % (std::uintmax_t{1} << 20) == 0)
    return std::to_string(bytes >> 20) + " MiB";
  return std::to_string(bytes) + " bytes";
}

struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

std::string systemReason(int error) {
  return std::strerror(error);
}

/// fsync()s a file or folder by path; returns errno or 0.
int syncPath(const std::string& path, int flags) {
  Fd f{::open(path.c_str(), flags | O_CLOEXEC)};
  if (f.fd < 0) return errno;
  if (::fsync(f.fd) != 0) return errno;
  return 0;
}

std::string folderOf(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

}  // namespace

std::string fileTypeName(unsigned int mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISLNK(mode)) return "a symbolic link";
  return "a special file";
}

std::string readInputFile(const std::string& path, const std::string& what, InputKind kind,
                          std::uintmax_t max_bytes) {
  // O_NONBLOCK: opening a FIFO with no writer must not block; fstat() on the
  // descriptor then decides, so the file cannot change type in between.
  Fd f{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (f.fd < 0) {
    const int error = errno;
    if (error == ENOENT) inputError(kind, path + ": cannot open " + what + ": no such file");
    inputError(kind, path + ": cannot open " + what + ": " + systemReason(error));
  }
  struct stat st {};
  if (::fstat(f.fd, &st) != 0)
    inputError(kind, path + ": cannot read " + what + ": " + systemReason(errno));
  if (!S_ISREG(st.st_mode))
    inputError(kind, path + ": not a regular file (found " + fileTypeName(st.st_mode) + "); a " +
                         what + " is read from a regular file only");
  const auto size = static_cast<std::uintmax_t>(st.st_size);
  if (size > max_bytes)
    inputError(kind, path + ": " + std::to_string(size) + " bytes, over the " +
                         sizeText(max_bytes) + " limit for a " + what);
  std::string data;
  data.resize(static_cast<std::size_t>(size));
  std::size_t done = 0;
  for (;;) {
    if (done == data.size()) {
      // The file may have grown since fstat(): read on, up to the limit.
      if (data.size() >= max_bytes + 1) break;
      data.resize(std::min<std::uintmax_t>(max_bytes + 1, data.size() + (1u << 16)));
    }
    const ssize_t n = ::read(f.fd, data.data() + done, data.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      inputError(kind, path + ": cannot read " + what + ": " + systemReason(errno));
    }
    if (n == 0) break;
    done += static_cast<std::size_t>(n);
  }
  data.resize(done);
  if (done > max_bytes)
    inputError(kind, path + ": over the " + sizeText(max_bytes) + " limit for a " + what);
  return data;
}

void commitPartialFile(const std::string& partial, const std::string& path) {
  if (const int error = syncPath(partial, O_RDONLY | O_NOFOLLOW)) {
    std::error_code ignored;
    fs::remove(partial, ignored);
    throw Error(path + ": cannot write: " + systemReason(error));
  }
  std::error_code ec;
  fs::rename(partial, path, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(partial, ignored);
    throw Error(path + ": cannot move the finished file into place: " + ec.message());
  }
  // The rename is durable once the folder's entry is on disk. A folder that
  // cannot be synced (some network file systems) leaves the file complete.
  syncPath(folderOf(path), O_RDONLY | O_DIRECTORY);
}

namespace {

/// A BufferedWriteStreamBuf over a descriptor; remembers the first errno.
class FdStreamBuf final : public BufferedWriteStreamBuf {
 public:
  explicit FdStreamBuf(int fd) : fd_(fd) {}
  int error() const { return error_; }

 protected:
  bool writeOut(const char* data, std::size_t size) override {
    const char* end = data + size;
    while (data < end) {
      const ssize_t n = ::write(fd_, data, static_cast<std::size_t>(end - data));
      if (n >= 0) {
        data += n;
      } else if (errno != EINTR) {
        error_ = errno;
        return false;
      }
    }
    return true;
  }

 private:
  int fd_;
  int error_ = 0;
};

}  // namespace

BufferedWriteStreamBuf::BufferedWriteStreamBuf() : buffer_(std::size_t{1} << 16) {
  setp(buffer_.data(), buffer_.data() + buffer_.size());
}

bool BufferedWriteStreamBuf::flushBuffer() {
  const auto size = static_cast<std::size_t>(pptr() - pbase());
  if (!failed_ && size > 0 && !writeOut(pbase(), size)) failed_ = true;
  setp(buffer_.data(), buffer_.data() + buffer_.size());
  return !failed_;
}

BufferedWriteStreamBuf::int_type BufferedWriteStreamBuf::overflow(int_type ch) {
  if (!flushBuffer()) return traits_type::eof();
  if (!traits_type::eq_int_type(ch, traits_type::eof())) {
    *pptr() = traits_type::to_char_type(ch);
    pbump(1);
  }
  return traits_type::not_eof(ch);
}

int BufferedWriteStreamBuf::sync() {
  return flushBuffer() ? 0 : -1;
}

int createPartialFile(const std::string& partial, const std::string& path) {
  // Two tries: the first may find a regular file left by an interrupted run.
  for (int attempt = 0; attempt < 2; ++attempt) {
    const int fd =
        ::open(partial.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (fd >= 0) return fd;
    const int error = errno;
    if (error != EEXIST)
      throw Error(path + ": cannot create the partial file " + partial + ": " +
                  systemReason(error));
    struct stat st {};
    if (::lstat(partial.c_str(), &st) != 0) continue;  // gone meanwhile: try again
    if (S_ISLNK(st.st_mode))
      throw Error(path + ": refusing to write: " + partial +
                  " is a symbolic link, and qplan never writes through a link; remove it");
    if (!S_ISREG(st.st_mode))
      throw Error(path + ": refusing to write: " + partial + " exists and is " +
                  fileTypeName(st.st_mode) + ", not a file left by an interrupted run; remove it");
    if (::unlink(partial.c_str()) != 0 && errno != ENOENT)
      throw Error(path + ": cannot remove the stale partial file " + partial + ": " +
                  systemReason(errno));
  }
  throw Error(path + ": cannot create the partial file " + partial +
              ": another process keeps creating it");
}

struct AtomicOutputFile::Impl {
  std::string partial;
  Fd file;
  std::unique_ptr<FdStreamBuf> buffer;
  std::unique_ptr<std::ostream> out;
  bool committed = false;

  /// Closes the descriptor and removes the partial file.
  void discard() {
    if (file.fd >= 0) ::close(file.fd);
    file.fd = -1;
    std::error_code ignored;
    fs::remove(partial, ignored);
  }
};

AtomicOutputFile::AtomicOutputFile(std::string path)
    : path_(std::move(path)), impl_(std::make_unique<Impl>()) {
  impl_->partial = path_ + ".partial";
  impl_->file.fd = createPartialFile(impl_->partial, path_);
  impl_->buffer = std::make_unique<FdStreamBuf>(impl_->file.fd);
  impl_->out = std::make_unique<std::ostream>(impl_->buffer.get());
}

AtomicOutputFile::~AtomicOutputFile() {
  if (!impl_->committed) impl_->discard();
}

std::ostream& AtomicOutputFile::stream() {
  return *impl_->out;
}

void AtomicOutputFile::commit() {
  impl_->committed = true;  // from here on, this function or commitPartialFile cleans up
  const bool written = impl_->buffer->flushBuffer() && !impl_->out->fail();
  const int write_error = impl_->buffer->error();
  int error = write_error;
  if (written && ::fsync(impl_->file.fd) != 0) error = errno;
  if (::close(impl_->file.fd) != 0 && error == 0) error = errno;
  impl_->file.fd = -1;
  if (!written || error != 0) {
    impl_->discard();
    throw Error(path_ + ": write failed" + (error ? ": " + systemReason(error) : std::string()));
  }
  commitPartialFile(impl_->partial, path_);
}

void writeFileAtomically(const std::string& path, std::string_view bytes) {
  AtomicOutputFile file(path);
  file.stream().write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  file.commit();
}

}  // namespace qplan
