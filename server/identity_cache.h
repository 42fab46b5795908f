// File: identity_cache.h
//
// IdentityCache: generated identities (core Identity: Ā and its lift) kept in memory, least
// recently used first out, under a byte budget. A miss regenerates from the spec — bit-identical,
// since generation is deterministic — so eviction is invisible to clients except for time.
// Streams hold their identity by shared_ptr, so evicting one in use frees it when they end.
// Thread-safe; generation itself runs on the caller's thread.
#pragma once

#include <cstdint>
#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>

#include "absl/status/statusor.h"
#include "core/avatar/identity.h"

namespace gaia {

struct IdentityCacheStats {
  uint64_t hits = 0, misses = 0, evictions = 0;
  size_t bytes = 0, entries = 0;
};

class IdentityCache {
 public:
  using Generate = std::function<absl::StatusOr<std::shared_ptr<const Identity>>()>;

  explicit IdentityCache(size_t budget_bytes) : budget_(budget_bytes) {}

  // The cached identity, or `generate()`'s result (then cached).
  absl::StatusOr<std::shared_ptr<const Identity>> Get(const std::string& id, const Generate& generate);
  bool Contains(const std::string& id) const;
  size_t BytesOf(const std::string& id) const;  // 0 when not cached
  void Erase(const std::string& id);
  IdentityCacheStats stats() const;

 private:
  struct Entry {
    std::shared_ptr<const Identity> identity;
    size_t bytes;
    std::list<std::string>::iterator position;
  };
  void EvictOverBudget();  // mu_ held

  size_t budget_;
  mutable std::mutex mu_;
  std::list<std::string> lru_;  // front = most recent
  std::unordered_map<std::string, Entry> entries_;
  IdentityCacheStats stats_;
};

}  // namespace gaia
