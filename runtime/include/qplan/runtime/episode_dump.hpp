#pragma once
// An episode dump file: JSON lines, gzip-compressed when the name ends in
// ".gz". Written under "<path>.partial" and renamed by commit(), so a failed
// run never leaves a half-written dump under the final name.
#include <memory>
#include <ostream>
#include <string>

namespace qplan::app {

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

}  // namespace qplan::app
