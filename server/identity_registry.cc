#include "server/identity_registry.h"

#include <fcntl.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "nlohmann/json.hpp"

namespace gaia {
namespace {

namespace fs = std::filesystem;

std::string ToJson(const ServerIdentitySpec& s) {
  nlohmann::json j;
  j["generator"] = s.generator;
  j["seed"] = s.spec.seed;
  j["z"] = s.spec.z;
  j["shape"] = s.spec.beta;
  j["truncation"] = s.spec.truncation;
  return j.dump();
}

std::optional<ServerIdentitySpec> FromJson(const std::string& text) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object()) return std::nullopt;
  try {
    ServerIdentitySpec s;
    s.generator = j.at("generator").get<std::string>();
    s.spec.seed = j.at("seed").get<uint64_t>();
    s.spec.z = j.at("z").get<std::vector<float>>();
    s.spec.beta = j.at("shape").get<std::vector<float>>();
    s.spec.truncation = j.at("truncation").get<float>();
    return s;
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

absl::Status SyncPath(const fs::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0) return absl::InternalError("registry: cannot open " + path.string());
  const int rc = ::fsync(fd);
  ::close(fd);
  return rc == 0 ? absl::OkStatus() : absl::InternalError("registry: fsync failed for " + path.string());
}

// temp file → fsync → rename → fsync(dir)
absl::Status WriteAtomically(const fs::path& path, const std::string& content) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << content;
    out.close();
    if (!out) return absl::InternalError("registry: cannot write " + tmp.string());
  }
  if (auto s = SyncPath(tmp, O_RDONLY); !s.ok()) return s;
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) return absl::InternalError("registry: cannot rename " + tmp.string() + ": " + ec.message());
  return SyncPath(path.parent_path(), O_RDONLY | O_DIRECTORY);
}

}  // namespace

IdentityRegistry::IdentityRegistry(std::string data_dir, std::string model_fingerprint)
    : dir_(data_dir.empty() ? "" : (fs::path(data_dir) / "identities").string()),
      fingerprint_(std::move(model_fingerprint)) {}

absl::Status IdentityRegistry::Load(std::vector<std::string>* skipped) {
  if (dir_.empty()) return absl::OkStatus();
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) return absl::InternalError("registry: cannot create " + dir_ + ": " + ec.message());
  std::lock_guard<std::mutex> lock(mu_);
  for (const auto& entry : fs::directory_iterator(dir_)) {
    const fs::path p = entry.path();
    if (p.extension() != ".json") continue;  // leftover .tmp files of an interrupted write
    std::ifstream in(p);
    std::stringstream text;
    text << in.rdbuf();
    const auto spec = FromJson(text.str());
    const std::string id = p.stem().string();
    if (!spec || IdentityId(fingerprint_, *spec) != id) {
      if (skipped) skipped->push_back(p.string());
      continue;
    }
    specs_[id] = *spec;
  }
  return absl::OkStatus();
}

absl::Status IdentityRegistry::Put(const std::string& id, const ServerIdentitySpec& spec) {
  std::lock_guard<std::mutex> lock(mu_);
  if (specs_.count(id)) return absl::OkStatus();
  if (!dir_.empty()) {
    if (auto s = WriteAtomically(fs::path(dir_) / (id + ".json"), ToJson(spec)); !s.ok()) return s;
  }
  specs_[id] = spec;
  return absl::OkStatus();
}

std::optional<ServerIdentitySpec> IdentityRegistry::Find(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = specs_.find(id);
  if (it != specs_.end()) return it->second;
  // Replicas may share the directory: an id another one registered is read on first use.
  if (dir_.empty() || id.size() != 64 || id.find_first_not_of("0123456789abcdef") != std::string::npos) {
    return std::nullopt;
  }
  std::ifstream in(fs::path(dir_) / (id + ".json"));
  if (!in) return std::nullopt;
  std::stringstream text;
  text << in.rdbuf();
  const auto spec = FromJson(text.str());
  if (!spec || IdentityId(fingerprint_, *spec) != id) return std::nullopt;
  specs_[id] = *spec;
  return spec;
}

bool IdentityRegistry::Remove(const std::string& id) {
  std::lock_guard<std::mutex> lock(mu_);
  if (!specs_.erase(id)) return false;
  if (!dir_.empty()) {
    std::error_code ec;
    fs::remove(fs::path(dir_) / (id + ".json"), ec);
  }
  return true;
}

std::vector<std::pair<std::string, ServerIdentitySpec>> IdentityRegistry::Page(const std::string& after,
                                                                               int limit) const {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<std::pair<std::string, ServerIdentitySpec>> page;
  for (auto it = specs_.upper_bound(after); it != specs_.end() && static_cast<int>(page.size()) < limit; ++it) {
    page.emplace_back(*it);
  }
  return page;
}

size_t IdentityRegistry::size() const {
  std::lock_guard<std::mutex> lock(mu_);
  return specs_.size();
}

}  // namespace gaia
