#include "qplan/runtime/run_folder.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "qplan/checksum.hpp"
#include "qplan/errors.hpp"
#include "qplan/file_io.hpp"
#include "qplan/plugin.hpp"
#include "qplan/runtime/build_info.hpp"
#include "qplan/version.hpp"

namespace qplan::runtime {

namespace fs = std::filesystem;

namespace {
constexpr const char* kManifest = "run.json";
}

int exitCodeOf(const std::exception& e) {
  if (dynamic_cast<const ConfigError*>(&e)) return 2;
  if (dynamic_cast<const PluginError*>(&e)) return 3;
  if (dynamic_cast<const FileFormatError*>(&e)) return 4;
  if (dynamic_cast<const NonFiniteError*>(&e)) return 6;
  return 1;
}

const char* errorLabelOf(const std::exception& e) {
  switch (exitCodeOf(e)) {
    case 2:
      return "config error";
    case 3:
      return "plugin error";
    case 4:
      return "file error";
    case 6:
      return "numerical error";
    default:
      return "error";
  }
}

std::string hashText(const std::string& text) {
  const std::uint64_t h = fnv1a64(text);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

nlohmann::json readJsonFile(const std::string& path, const std::string& what) {
  const std::string text = readInputFile(path, what, InputKind::DataFile, kMaxConfigFileBytes);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw FileFormatError(path + ": not valid JSON: " + e.what());
  }
}

nlohmann::json readManifest(const std::string& dir) {
  const fs::path path = fs::path(dir) / kManifest;
  std::error_code ec;
  if (!fs::exists(path, ec)) return nullptr;
  nlohmann::json j = readJsonFile(path.string(), "run manifest");
  if (!j.is_object() || !j.contains("state") || !j["state"].is_string())
    throw FileFormatError(path.string() + ": not a qplan run manifest (no \"state\")");
  return j;
}

void removeOutputs(const std::string& dir, const std::vector<std::string>& outputs) {
  for (const auto& name : outputs) {
    if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos)
      throw std::logic_error("removeOutputs: '" + name + "' is not one file name");
    for (const std::string& file : {name, name + ".partial"}) {
      const fs::path p = fs::path(dir) / file;
      struct stat st {};
      if (::lstat(p.c_str(), &st) != 0) continue;
      // remove_all() removes a link itself and never descends through one.
      if (S_ISDIR(st.st_mode))
        fs::remove_all(p);
      else
        fs::remove(p);
    }
  }
}

void requireFoldersInside(const std::string& root, const std::string& relative) {
  fs::path at(root);
  for (const auto& part : fs::path(relative)) {
    at /= part;
    struct stat st {};
    if (::lstat(at.c_str(), &st) != 0) return;  // nothing below exists yet
    if (S_ISLNK(st.st_mode))
      throw ConfigError("--out " + root + ": " + at.string() +
                        " is a symbolic link; qplan never writes or removes through a link "
                        "out of --out (remove the link or choose another --out)");
    if (!S_ISDIR(st.st_mode))
      throw ConfigError("--out " + root + ": " + at.string() +
                        " exists and is not a folder, where qplan keeps a run");
  }
}

bool prepareRunFolder(const std::string& dir, FolderMode mode,
                      const std::vector<std::string>& outputs) {
  std::error_code ec;
  if (!fs::exists(dir, ec)) return false;
  if (!fs::is_directory(dir, ec))
    throw ConfigError("--out " + dir + ": exists and is not a folder");
  std::vector<std::string> entries;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    // A kill while the first manifest was written leaves only this behind.
    if (name == std::string(kManifest) + ".partial") continue;
    entries.push_back(name);
  }
  if (entries.empty()) return false;
  std::sort(entries.begin(), entries.end());
  const bool has_manifest = std::find(entries.begin(), entries.end(), kManifest) != entries.end();
  std::string listing;
  for (std::size_t i = 0; i < entries.size() && i < 6; ++i) listing += (i ? ", " : "") + entries[i];
  if (entries.size() > 6) listing += ", ... (" + std::to_string(entries.size()) + " entries)";
  switch (mode) {
    case FolderMode::Fresh:
      throw ConfigError("--out " + dir + ": the folder is not empty (it holds " + listing +
                        "); give --resume to continue the run recorded there, --overwrite to "
                        "replace qplan's outputs, or another --out");
    case FolderMode::Overwrite:
      if (!has_manifest)
        throw ConfigError("--out " + dir + ": --overwrite refused: the folder holds " + listing +
                          " but no qplan run manifest (run.json), so these may not be qplan's "
                          "files; remove them yourself or choose another --out");
      removeOutputs(dir, outputs);
      return false;
    case FolderMode::Resume:
      if (!has_manifest)
        throw ConfigError("--out " + dir + ": --resume: the folder holds " + listing +
                          " but no qplan run manifest (run.json); nothing to resume");
      return true;
  }
  return has_manifest;
}

struct RunManifest::Impl {
  nlohmann::json fields;
};

RunManifest::RunManifest(std::string dir, const nlohmann::json& fields)
    : dir_(std::move(dir)), impl_(new Impl{fields}) {
  impl_->fields["qplan_version"] = kVersion;
  impl_->fields["plugin_abi"] = kPluginAbiVersion;
  // What this qplan was built from and with; a caller's "build" keys (the
  // policy's kernel_instruction_set) are kept beside it.
  nlohmann::json build = nlohmann::json::parse(buildInfoJson());
  if (impl_->fields.contains("build")) build.update(impl_->fields["build"]);
  impl_->fields["build"] = std::move(build);
}

RunManifest::~RunManifest() {
  delete impl_;
}

void RunManifest::write(const char* state) {
  impl_->fields["state"] = state;
  writeFileAtomically((fs::path(dir_) / kManifest).string(), impl_->fields.dump(2) + "\n");
}

void RunManifest::running() {
  impl_->fields.erase("error");
  impl_->fields.erase("exit_code");
  write("running");
}

void RunManifest::complete() {
  write("complete");
}

void RunManifest::failed(const std::exception& e) {
  impl_->fields["error"] = e.what();
  impl_->fields["exit_code"] = exitCodeOf(e);
  try {
    write("failed");
  } catch (const std::exception&) {
    // The original error matters more; the manifest then still says running.
  }
}

void requireSameRun(const std::string& dir, const nlohmann::json& manifest,
                    const nlohmann::json& expected) {
  for (const char* key : {"kind", "config_hash", "plugins"}) {
    const nlohmann::json got = manifest.contains(key) ? manifest[key] : nlohmann::json(nullptr);
    if (got != expected[key])
      throw ConfigError("--resume " + dir + ": run.json records " + key + " " + got.dump() +
                        ", this command has " + expected[key].dump() +
                        (std::string(key) == "config_hash"
                             ? " (the config, after base: and --set, differs from the run's)"
                             : "") +
                        "; resume with the same config and plugins, or use --overwrite");
  }
}

}  // namespace qplan::runtime
