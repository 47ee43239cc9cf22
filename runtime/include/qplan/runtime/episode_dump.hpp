#pragma once
// An episode dump file: JSON lines, gzip-compressed when the name ends in
// ".gz". Written under "<path>.partial" and renamed by commit(), so a failed
// run never leaves a half-written dump under the final name.
#include <cstddef>
#include <memory>
#include <ostream>
#include <string>

namespace qplan::runtime {

class EpisodeDumpFile {
 public:
  /// Throws Error when the file cannot be created.
  explicit EpisodeDumpFile(std::string path);
  ~EpisodeDumpFile();  // removes the partial file unless committed
  EpisodeDumpFile(const EpisodeDumpFile&) = delete;
  EpisodeDumpFile& operator=(const EpisodeDumpFile&) = delete;

  std::ostream& stream();
  /// Flushes, closes and moves the file to its final name. Throws Error.
  void commit();
  const std::string& path() const { return path_; }

 private:
  struct Impl;
  std::string path_;
  std::unique_ptr<Impl> impl_;
};

/// Reads a dump written by EpisodeDumpFile (or any text file; gunzipped when
/// the name ends in ".gz") line by line, streaming: memory stays bounded by
/// the longest line. Not thread safe.
class DumpLineReader {
 public:
  /// Throws FileFormatError naming `path` when it cannot be opened.
  explicit DumpLineReader(std::string path);
  ~DumpLineReader();
  DumpLineReader(const DumpLineReader&) = delete;
  DumpLineReader& operator=(const DumpLineReader&) = delete;

  /// The next line without its '\n'; false at the end of the file. Throws
  /// FileFormatError naming the file on a read or decompression error, on a
  /// last line without '\n' (a truncated file) and on a line over 256 MiB.
  bool next(std::string& line);
  /// 1-based number of the line `next` returned last.
  std::size_t lineNumber() const { return line_number_; }
  const std::string& path() const { return path_; }

 private:
  struct Impl;
  std::string path_;
  std::size_t line_number_ = 0;
  std::unique_ptr<Impl> impl_;
};

}  // namespace qplan::runtime
