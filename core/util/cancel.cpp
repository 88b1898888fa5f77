#include "core/util/cancel.h"

#include <algorithm>

namespace lcnp {

CancelToken CancelToken::flag() {
  CancelToken t;
  t.flags_.push_back(std::make_shared<std::atomic<bool>>(false));
  return t;
}

CancelToken CancelToken::deadline(Clock::time_point when) {
  CancelToken t;
  t.deadline_ = when;
  return t;
}

void CancelToken::cancel() const {
  for (const auto& f : flags_) f->store(true);
}

void CancelToken::reset() const {
  for (const auto& f : flags_) f->store(false);
}

bool CancelToken::cancelled() const {
  for (const auto& f : flags_)
    if (f->load(std::memory_order_relaxed)) return true;
  return deadline_ && Clock::now() >= *deadline_;
}

CancelToken operator||(const CancelToken& a, const CancelToken& b) {
  CancelToken t = a;
  t.flags_.insert(t.flags_.end(), b.flags_.begin(), b.flags_.end());
  if (b.deadline_) t.deadline_ = a.deadline_ ? std::min(*a.deadline_, *b.deadline_) : *b.deadline_;
  return t;
}

} // namespace lcnp
