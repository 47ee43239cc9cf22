#pragma once
// Run folders that cannot lie (docs/reliability.md, "Run folders and exact
// resume"): `--out` into a folder holding anything is refused unless the run
// overwrites qplan's own outputs there or resumes the same run, and every run
// folder holds a manifest, run.json, whose `state` says whether the run is
// running (or was killed), complete or failed.
// Used by libqplan_runtime (train, curriculum) and by the qplan command
// (bench, sweep): every run folder has the same manifest.
#include <exception>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "qplan/runtime/exit_codes.hpp"
#include "qplan/runtime/training.hpp"

namespace qplan::runtime {

/// FNV-1a 64 of `text` as 16 hex digits (the manifests' config_hash).
std::string hashText(const std::string& text);

/// The JSON document in the file `path` (a data file of at most
/// kMaxConfigFileBytes; `what` names its role in errors). Throws
/// FileFormatError naming the file when it is unreadable or not valid JSON.
nlohmann::json readJsonFile(const std::string& path, const std::string& what);

/// The manifest of `dir` (dir/run.json), or a null json when there is none.
/// Throws FileFormatError naming the file when it is not valid JSON.
nlohmann::json readManifest(const std::string& dir);

/// Applies `mode` to `dir` before anything is written there. `outputs` are
/// the names (files or folders) qplan writes into it; Overwrite removes those
/// only. Throws ConfigError naming the folder when it is not a folder, is
/// refused as non-empty, or (Overwrite) has no run.json. Resume is checked by
/// the caller against the manifest; here it only requires a manifest in a
/// non-empty folder. Returns whether the folder holds a manifest.
bool prepareRunFolder(const std::string& dir, FolderMode mode,
                      const std::vector<std::string>& outputs);

/// Removes `outputs` (and their ".partial" files) from `dir`, nothing else.
/// Each is looked at with lstat(): a file, or a link itself (never what it
/// points to), is unlinked; a folder is removed with what it holds, whose
/// links are removed, not followed. `outputs` are qplan's own names: one
/// path component each, never "." or "..".
void removeOutputs(const std::string& dir, const std::vector<std::string>& outputs);

/// Checks that each folder on the way from `root` down to `root/relative`
/// that exists is a real folder, not a symbolic link or a file, so that
/// writing or removing there never leaves `root`. `relative` is made of
/// names that passed requireOutputName(). Throws ConfigError naming the
/// offending path.
void requireFoldersInside(const std::string& root, const std::string& relative);

/// Writes dir/run.json atomically at each state transition.
class RunManifest {
 public:
  /// `fields`: kind, command, config_hash, plugins and anything else recorded;
  /// qplan_version, plugin_abi and state are added here.
  RunManifest(std::string dir, const nlohmann::json& fields);
  ~RunManifest();
  RunManifest(const RunManifest&) = delete;
  RunManifest& operator=(const RunManifest&) = delete;
  void running();
  void complete();
  /// state failed, with the error message and the exit code it gives.
  void failed(const std::exception& e);

 private:
  void write(const char* state);
  std::string dir_;
  struct Impl;
  Impl* impl_;
};

/// Checks that a manifest read back for --resume records the same run:
/// kind, config hash and plugins (names, versions, paths). Throws ConfigError
/// naming the folder and the difference.
void requireSameRun(const std::string& dir, const nlohmann::json& manifest,
                    const nlohmann::json& expected);

}  // namespace qplan::runtime
