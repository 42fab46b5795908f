#include "server/identity_registry.h"

#include <filesystem>

#include "core/io/file_bytes.h"
#include "core/util/status_macros.h"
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
    const absl::StatusOr<std::string> text = ReadFileBytes(p.string(), "registry");
    const auto spec = text.ok() ? FromJson(*text) : std::nullopt;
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
    RETURN_IF_ERROR(WriteFileAtomically((fs::path(dir_) / (id + ".json")).string(), ToJson(spec), "registry"));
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
  const absl::StatusOr<std::string> text = ReadFileBytes((fs::path(dir_) / (id + ".json")).string(), "registry");
  if (!text.ok()) return std::nullopt;
  const auto spec = FromJson(*text);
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
