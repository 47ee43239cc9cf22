#include "qplan/runtime/episode_dump.hpp"

#include <zlib.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <streambuf>

#include "qplan/errors.hpp"
#include "qplan/file_io.hpp"

namespace qplan::app {

namespace {

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

/// A write-only streambuf over a zlib gzFile.
class GzipStreamBuf final : public std::streambuf {
 public:
  explicit GzipStreamBuf(const std::string& path) : file_(gzopen(path.c_str(), "wb6")) {
    setp(buffer_.data(), buffer_.data() + buffer_.size());
  }
  ~GzipStreamBuf() override { close(); }
  bool isOpen() const { return file_ != nullptr; }
  /// False if any write or the close failed.
  bool close() {
    if (!file_) return ok_;
    ok_ = flushBuffer() && ok_;
    ok_ = gzclose(file_) == Z_OK && ok_;
    file_ = nullptr;
    return ok_;
  }

 protected:
  int_type overflow(int_type ch) override {
    if (!flushBuffer()) return traits_type::eof();
    if (!traits_type::eq_int_type(ch, traits_type::eof())) {
      *pptr() = traits_type::to_char_type(ch);
      pbump(1);
    }
    return traits_type::not_eof(ch);
  }
  int sync() override { return flushBuffer() ? 0 : -1; }

 private:
  bool flushBuffer() {
    const auto n = static_cast<unsigned>(pptr() - pbase());
    if (n > 0 && (!file_ || gzwrite(file_, pbase(), n) != static_cast<int>(n))) ok_ = false;
    setp(buffer_.data(), buffer_.data() + buffer_.size());
    return ok_;
  }

  gzFile file_;
  bool ok_ = true;
  std::array<char, 1 << 16> buffer_{};
};

}  // namespace

struct EpisodeDumpFile::Impl {
  std::string partial;
  std::unique_ptr<GzipStreamBuf> gzip;
  std::ofstream plain;
  std::unique_ptr<std::ostream> gzip_stream;
  bool committed = false;
};

EpisodeDumpFile::EpisodeDumpFile(std::string path)
    : path_(std::move(path)), impl_(std::make_unique<Impl>()) {
  impl_->partial = path_ + ".partial";
  if (endsWith(path_, ".gz")) {
    impl_->gzip = std::make_unique<GzipStreamBuf>(impl_->partial);
    if (!impl_->gzip->isOpen()) throw Error(path_ + ": cannot open for writing");
    impl_->gzip_stream = std::make_unique<std::ostream>(impl_->gzip.get());
  } else {
    impl_->plain.open(impl_->partial, std::ios::trunc);
    if (!impl_->plain) throw Error(path_ + ": cannot open for writing");
  }
}

EpisodeDumpFile::~EpisodeDumpFile() {
  if (impl_->committed) return;
  if (impl_->gzip) impl_->gzip->close();
  impl_->plain.close();
  std::error_code ignored;
  std::filesystem::remove(impl_->partial, ignored);
}

std::ostream& EpisodeDumpFile::stream() {
  return impl_->gzip ? *impl_->gzip_stream : static_cast<std::ostream&>(impl_->plain);
}

void EpisodeDumpFile::commit() {
  bool ok = static_cast<bool>(stream().flush());
  if (impl_->gzip) {
    ok = impl_->gzip->close() && ok;
  } else {
    impl_->plain.close();
    ok = ok && !impl_->plain.fail();
  }
  impl_->committed = true;  // from here on commitPartialFile() owns the partial file
  if (!ok) {
    std::error_code ignored;
    std::filesystem::remove(impl_->partial, ignored);
    throw Error(path_ + ": write failed");
  }
  commitPartialFile(impl_->partial, path_);
}

}  // namespace qplan::app
