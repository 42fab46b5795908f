#include "server/identity_cache.h"

namespace gaia {

absl::StatusOr<std::shared_ptr<const Identity>> IdentityCache::Get(const std::string& id, const Generate& generate) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    auto it = entries_.find(id);
    if (it != entries_.end()) {
      ++stats_.hits;
      lru_.splice(lru_.begin(), lru_, it->second.position);
      return it->second.identity;
    }
    ++stats_.misses;
  }
  absl::StatusOr<std::shared_ptr<const Identity>> identity = generate();
  if (!identity.ok()) return identity.status();
  std::lock_guard<std::mutex> lock(mu_);
  auto it = entries_.find(id);
  if (it != entries_.end()) return it->second.identity;  // generated meanwhile by another caller
  lru_.push_front(id);
  const size_t bytes = (*identity)->bytes();
  entries_[id] = Entry{*identity, bytes, lru_.begin()};
  stats_.bytes += bytes;
  EvictOverBudget();
  return *identity;
}

void IdentityCache::EvictOverBudget() {
  // Keep at least the newest entry, even when it alone exceeds the budget.
  while (stats_.bytes > budget_ && lru_.size() > 1) {
    const std::string victim = lru_.back();
    lru_.pop_back();
    stats_.bytes -= entries_[victim].bytes;
    entries_.erase(victim);
    ++stats_.evictions;
  }
}

bool IdentityCache::Contains(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mu_);
  return entries_.count(id) > 0;
}

size_t IdentityCache::BytesOf(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = entries_.find(id);
  return it == entries_.end() ? 0 : it->second.bytes;
}

void IdentityCache::Erase(const std::string& id) {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = entries_.find(id);
  if (it == entries_.end()) return;
  stats_.bytes -= it->second.bytes;
  lru_.erase(it->second.position);
  entries_.erase(it);
}

IdentityCacheStats IdentityCache::stats() const {
  std::lock_guard<std::mutex> lock(mu_);
  IdentityCacheStats s = stats_;
  s.entries = entries_.size();
  return s;
}

}  // namespace gaia
