#pragma once
// Reading inputs and writing outputs with the promises of docs/reliability.md.
//
// Inputs are regular files of bounded size. A directory, FIFO, socket or
// device (/dev/zero) is refused before a byte is read, so nothing blocks or
// reads for ever, and the error names the file.
//
// Outputs are never truncated under their final name. They are written to a
// partial file in the same folder, flushed and fsync()ed, then renamed over
// the final name, and the folder is fsync()ed. A crash, a kill, a full disk or
// a file-size limit leaves at most a `.partial` file behind; a reader of the
// final name sees the old file or the complete new one.
//
// Outputs cannot be redirected: the partial file is always a new file,
// created with O_CREAT|O_EXCL|O_NOFOLLOW, so a symbolic link (or a FIFO, a
// device) planted under the partial name is never opened or written
// through; it is refused, naming it. A regular file left under that name by
// an interrupted run is removed (only that name) and created anew. The
// rename replaces a link under the final name by the file, never its target.
//
// Thread safety: all functions may be called concurrently on different paths.
#include <cstdint>
#include <memory>
#include <ostream>
#include <streambuf>
#include <string>
#include <string_view>
#include <vector>

namespace qplan {

/// Which typed error a defective input raises: ConfigError (exit 2) for
/// configs, FileFormatError (exit 4) for data files (maps, scenarios, weights,
/// rules tables, images).
enum class InputKind { Config, DataFile };

/// Documented size limits (docs/reliability.md).
inline constexpr std::uintmax_t kMaxConfigFileBytes = std::uintmax_t{16} << 20;
inline constexpr std::uintmax_t kMaxDataFileBytes = std::uintmax_t{512} << 20;

/// What a file of st_mode `mode` is, for messages: "a directory", "a FIFO",
/// "a socket", "a device", "a symbolic link" or "a special file".
std::string fileTypeName(unsigned int mode);

/// The whole content of the regular file `path`. `what` names the file's role
/// in messages ("weights file", "rules table"). Throws the error of `kind`
/// naming the path when it is missing, not a regular file, larger than
/// `max_bytes`, or unreadable.
std::string readInputFile(const std::string& path, const std::string& what, InputKind kind,
                          std::uintmax_t max_bytes);

/// Writes `bytes` to `path` atomically and durably (see above). Throws Error
/// naming the path on any failure; `path` is then left as it was.
void writeFileAtomically(const std::string& path, std::string_view bytes);

/// Creates `partial` (the partial file of the output `path`) as a new, empty
/// regular file and returns its descriptor, open for writing (O_CLOEXEC; the
/// caller closes it). Never opens an existing name (see above). Throws Error
/// naming `path` and `partial` when it cannot, e.g. a link is planted there.
int createPartialFile(const std::string& partial, const std::string& path);

/// Makes a partial file written by other code (zlib, OMPL) final: fsync,
/// rename over `path`, fsync the folder. Throws Error naming `path`.
void commitPartialFile(const std::string& partial, const std::string& path);

/// A write-only streambuf with a 64 KiB buffer; a subclass says how a full
/// buffer is written out (to a descriptor, through zlib). Once a write has
/// failed, every later one fails too. Not thread safe.
class BufferedWriteStreamBuf : public std::streambuf {
 public:
  BufferedWriteStreamBuf();
  /// Writes out what is buffered; false once any write failed.
  bool flushBuffer();
  bool failed() const { return failed_; }

 protected:
  /// Writes all `size` bytes of `data`; false when it could not.
  virtual bool writeOut(const char* data, std::size_t size) = 0;
  int_type overflow(int_type ch) override;
  int sync() override;

 private:
  std::vector<char> buffer_;
  bool failed_ = false;
};

/// An output written in pieces (a CSV, a log): stream() writes to
/// `path + ".partial"`, commit() makes it final. Destroyed without commit()
/// (an exception, a failed run), it removes the partial file.
/// Not thread safe.
class AtomicOutputFile {
 public:
  /// Throws Error naming `path` when the partial file cannot be created.
  explicit AtomicOutputFile(std::string path);
  ~AtomicOutputFile();
  AtomicOutputFile(const AtomicOutputFile&) = delete;
  AtomicOutputFile& operator=(const AtomicOutputFile&) = delete;

  std::ostream& stream();
  const std::string& path() const { return path_; }
  /// Flushes, checks every write succeeded, and commits. Throws Error naming
  /// the path (and the system's reason, e.g. "No space left on device").
  void commit();

 private:
  struct Impl;
  std::string path_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace qplan
