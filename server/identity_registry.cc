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
  if (!s.photo_sha256.empty()) j["photo_sha256"] = s.photo_sha256;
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
    if (j.contains("photo_sha256")) s.photo_sha256 = j.at("photo_sha256").get<std::string>();
    return s;
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

fs::path PhotoPath(const std::string& dir, const std::string& id) { return fs::path(dir) / (id + ".photo"); }

// The spec of DIR/<id>.json with its photo read back from DIR/<id>.photo (which must hash to the
// spec's photo_sha256), or nullopt.
std::optional<ServerIdentitySpec> ReadSpec(const std::string& dir, const std::string& id) {
  const absl::StatusOr<std::string> text = ReadFileBytes((fs::path(dir) / (id + ".json")).string(), "registry");
  std::optional<ServerIdentitySpec> spec = text.ok() ? FromJson(*text) : std::nullopt;
  if (!spec || spec->photo_sha256.empty()) return spec;
  absl::StatusOr<std::string> photo = ReadFileBytes(PhotoPath(dir, id).string(), "registry");
  if (!photo.ok() || Sha256Hex(*photo) != spec->photo_sha256) return std::nullopt;
  spec->photo = *std::move(photo);
  return spec;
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
    const std::string id = p.stem().string();
    const auto spec = ReadSpec(dir_, id);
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
    // The photo first: a spec file is never left without its photo.
    if (!spec.photo_sha256.empty()) RETURN_IF_ERROR(WriteFileAtomically(PhotoPath(dir_, id).string(), spec.photo, "registry"));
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
  const auto spec = ReadSpec(dir_, id);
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
    fs::remove(PhotoPath(dir_, id), ec);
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
