// File: identity_registry.h
//
// IdentityRegistry: every identity id the server knows, with its spec, in id order. With a data
// directory each spec is a file DIR/identities/<id>.json written crash-safely (WriteFileAtomically:
// temporary file, fsync, rename, fsync of the directory), so ids survive a restart (and a crash at any point
// leaves either the old or the new state); files that do not parse, or whose content does not
// hash to their name, are skipped at load and reported. A photo identity's photo is the file
// DIR/identities/<id>.photo beside its spec (written first; read back and checked against the
// spec's photo_sha256; deleted with it) — the only place the server keeps a photo. Replicas may share the directory: an id
// not known in memory is looked up on disk on first use. Thread-safe.
#pragma once

#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "server/identity_id.h"

namespace gaia {

class IdentityRegistry {
 public:
  // `data_dir` empty: in memory only. `model_fingerprint` checks loaded files.
  IdentityRegistry(std::string data_dir, std::string model_fingerprint);

  // Reads DIR/identities/*.json; returns the number loaded, and fills `skipped` with the rest.
  absl::Status Load(std::vector<std::string>* skipped);

  absl::Status Put(const std::string& id, const ServerIdentitySpec& spec);
  std::optional<ServerIdentitySpec> Find(const std::string& id) const;
  bool Remove(const std::string& id);  // false if unknown
  // Up to `limit` ids greater than `after`, in order.
  std::vector<std::pair<std::string, ServerIdentitySpec>> Page(const std::string& after, int limit) const;
  size_t size() const;

 private:
  std::string dir_;
  std::string fingerprint_;
  mutable std::mutex mu_;
  mutable std::map<std::string, ServerIdentitySpec> specs_;  // Find caches ids read from disk
};

}  // namespace gaia
