#include "qplan/runtime/episode_dump.hpp"

#include <unistd.h>
#include <zlib.h>

#include <cstdio>
#include <filesystem>
#include <streambuf>

#include "qplan/errors.hpp"
#include "qplan/file_io.hpp"

namespace qplan::runtime {

namespace {

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// A BufferedWriteStreamBuf through a zlib gzFile.
class GzipStreamBuf final : public BufferedWriteStreamBuf {
 public:
  /// Takes over `fd` (closed by close(), or here when zlib cannot use it).
  explicit GzipStreamBuf(int fd) : file_(gzdopen(fd, "wb6")) {
    if (!file_) ::close(fd);
  }
  ~GzipStreamBuf() override { close(); }
  bool isOpen() const { return file_ != nullptr; }
  /// False if any write or the close failed.
  bool close() {
    if (!file_) return !failed() && closed_ok_;
    const bool flushed = flushBuffer();
    closed_ok_ = gzclose(file_) == Z_OK;
    file_ = nullptr;
    return flushed && closed_ok_;
  }

 protected:
  bool writeOut(const char* data, std::size_t size) override {
    return file_ && gzwrite(file_, data, static_cast<unsigned>(size)) == static_cast<int>(size);
  }

 private:
  gzFile file_;
  bool closed_ok_ = true;
};

}  // namespace

struct EpisodeDumpFile::Impl {
  std::string partial;
  std::unique_ptr<GzipStreamBuf> gzip;
  std::unique_ptr<AtomicOutputFile> plain;
  std::unique_ptr<std::ostream> gzip_stream;
  bool committed = false;
};

EpisodeDumpFile::EpisodeDumpFile(std::string path)
    : path_(std::move(path)), impl_(std::make_unique<Impl>()) {
  impl_->partial = path_ + ".partial";
  if (endsWith(path_, ".gz")) {
    impl_->gzip = std::make_unique<GzipStreamBuf>(createPartialFile(impl_->partial, path_));
    if (!impl_->gzip->isOpen()) {
      std::error_code ignored;
      std::filesystem::remove(impl_->partial, ignored);
      throw Error(path_ + ": cannot open for writing");
    }
    impl_->gzip_stream = std::make_unique<std::ostream>(impl_->gzip.get());
  } else {
    impl_->plain = std::make_unique<AtomicOutputFile>(path_);
  }
}

EpisodeDumpFile::~EpisodeDumpFile() {
  if (impl_->committed || !impl_->gzip) return;  // a plain dump's file cleans up itself
  impl_->gzip->close();
  std::error_code ignored;
  std::filesystem::remove(impl_->partial, ignored);
}

std::ostream& EpisodeDumpFile::stream() {
  return impl_->gzip ? *impl_->gzip_stream : impl_->plain->stream();
}

void EpisodeDumpFile::commit() {
  if (impl_->plain) {
    impl_->committed = true;
    impl_->plain->commit();
    return;
  }
  bool ok = static_cast<bool>(stream().flush());
  ok = impl_->gzip->close() && ok;
  impl_->committed = true;  // from here on commitPartialFile() owns the partial file
  if (!ok) {
    std::error_code ignored;
    std::filesystem::remove(impl_->partial, ignored);
    throw Error(path_ + ": write failed");
  }
  commitPartialFile(impl_->partial, path_);
}

struct DumpLineReader::Impl {
  gzFile file = nullptr;  // gzread also reads an uncompressed file as it is
  std::string buffer;
  std::size_t pos = 0;
  bool eof = false;
};

DumpLineReader::DumpLineReader(std::string path)
    : path_(std::move(path)), impl_(std::make_unique<Impl>()) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path_, ec))
    throw FileFormatError(path_ + ": not found or not a regular file");
  impl_->file = gzopen(path_.c_str(), "rb");
  if (!impl_->file) throw FileFormatError(path_ + ": cannot open for reading");
  gzbuffer(impl_->file, 1 << 17);
}

DumpLineReader::~DumpLineReader() {
  if (impl_->file) gzclose(impl_->file);
}

bool DumpLineReader::next(std::string& line) {
  constexpr std::size_t kMaxLine = std::size_t{256} << 20;
  line.clear();
  for (;;) {
    const std::size_t newline = impl_->buffer.find('\n', impl_->pos);
    if (newline != std::string::npos) {
      line.append(impl_->buffer, impl_->pos, newline - impl_->pos);
      impl_->pos = newline + 1;
      ++line_number_;
      return true;
    }
    line.append(impl_->buffer, impl_->pos, std::string::npos);
    impl_->buffer.clear();
    impl_->pos = 0;
    if (line.size() > kMaxLine)
      throw FileFormatError(path_ + ":" + std::to_string(line_number_ + 1) +
                            ": a line longer than 256 MiB");
    if (impl_->eof) {
      if (!line.empty())
        throw FileFormatError(path_ + ":" + std::to_string(line_number_ + 1) +
                              ": the last line has no newline (a truncated file?)");
      return false;
    }
    impl_->buffer.resize(1 << 16);
    const int n = gzread(impl_->file, impl_->buffer.data(), static_cast<unsigned>(1 << 16));
    if (n < 0) {
      int code = 0;
      const char* message = gzerror(impl_->file, &code);
      throw FileFormatError(path_ + ": read failed: " + (message ? message : "unknown error"));
    }
    impl_->buffer.resize(static_cast<std::size_t>(n));
    if (n == 0) {
      int code = 0;
      gzerror(impl_->file, &code);
      if (code != Z_OK && code != Z_BUF_ERROR)
        throw FileFormatError(path_ + ": read failed (corrupt gzip data)");
      if (code == Z_BUF_ERROR) throw FileFormatError(path_ + ": truncated gzip data");
      impl_->eof = true;
    }
  }
}

}  // namespace qplan::runtime
