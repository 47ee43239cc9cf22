#include "qplan/file_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "qplan/errors.hpp"

namespace qplan {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void inputError(InputKind kind, const std::string& message) {
  if (kind == InputKind::Config) throw ConfigError(message);
  throw FileFormatError(message);
}

std::string fileTypeName(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  return "a special file";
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
  if (const int error = syncPath(partial, O_RDONLY)) {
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

struct AtomicOutputFile::Impl {
  std::string partial;
  std::ofstream out;
  bool committed = false;
};

AtomicOutputFile::AtomicOutputFile(std::string path)
    : path_(std::move(path)), impl_(std::make_unique<Impl>()) {
  impl_->partial = path_ + ".partial";
  impl_->out.open(impl_->partial, std::ios::binary | std::ios::trunc);
  if (!impl_->out) throw Error(path_ + ": cannot open for writing: " + systemReason(errno));
}

AtomicOutputFile::~AtomicOutputFile() {
  if (impl_->committed) return;
  impl_->out.close();
  std::error_code ignored;
  fs::remove(impl_->partial, ignored);
}

std::ostream& AtomicOutputFile::stream() {
  return impl_->out;
}

void AtomicOutputFile::commit() {
  errno = 0;
  impl_->out.flush();
  const int flush_error = errno;
  impl_->out.close();
  if (impl_->out.fail()) {
    std::error_code ignored;
    fs::remove(impl_->partial, ignored);
    impl_->committed = true;  // nothing left to remove
    throw Error(path_ + ": write failed" +
                (flush_error ? ": " + systemReason(flush_error) : std::string()));
  }
  impl_->committed = true;
  commitPartialFile(impl_->partial, path_);
}

void writeFileAtomically(const std::string& path, std::string_view bytes) {
  AtomicOutputFile file(path);
  file.stream().write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  file.commit();
}

}  // namespace qplan
