#include "core/geom/segment_sweep.h"

#include <algorithm>
#include <set>

namespace lcnp {

namespace {

bool lexLess(Vec2 p, Vec2 q) { return p.x < q.x || (p.x == q.x && p.y < q.y); }

int orient(Vec2 a, Vec2 b, Vec2 c) {
  const double v = cross(b - a, c - a);
  return (v > 0) - (v < 0);
}

// A segment with its endpoints in sweep order (l before r).
struct Oriented {
  Vec2 l, r;
};

// Is s below t where both are crossed by the sweep line (and do not cross each other before it)?
// The one that starts later is placed against the other's supporting line: its left end, or when that
// lies on the line (a shared start, a touch), its right end. Ties (collinear) fall back to the index.
struct Below {
  const std::vector<Oriented>* segs;
  bool operator()(size_t si, size_t ti) const {
    if (si == ti) return false;
    const Oriented& s = (*segs)[si];
    const Oriented& t = (*segs)[ti];
    if (lexLess(t.l, s.l)) {  // s starts later: where is s against t?
      int o = orient(t.l, t.r, s.l);
      if (o == 0) o = orient(t.l, t.r, s.r);
      return o != 0 ? o < 0 : si < ti;
    }
    int o = orient(s.l, s.r, t.l);  // t starts later (or together): where is t against s?
    if (o == 0) o = orient(s.l, s.r, t.r);
    return o != 0 ? o > 0 : si < ti;
  }
};

struct Event {
  Vec2 p;
  bool insert;
  size_t seg;
};

} // namespace

std::optional<std::pair<size_t, size_t>> findMeetingPair(const std::vector<Segment2>& in, const SegmentsMeet& meet) {
  std::vector<Oriented> segs(in.size());
  std::vector<Event> events;
  events.reserve(2 * in.size());
  for (size_t i = 0; i < in.size(); ++i) {
    segs[i] = lexLess(in[i].b, in[i].a) ? Oriented{in[i].b, in[i].a} : Oriented{in[i].a, in[i].b};
    events.push_back({segs[i].l, true, i});
    events.push_back({segs[i].r, false, i});
  }
  // At one point, every insertion before any removal: all segments through it are in the order
  // together, so touching at a shared endpoint is seen.
  std::sort(events.begin(), events.end(), [](const Event& e, const Event& f) {
    if (lexLess(e.p, f.p)) return true;
    if (lexLess(f.p, e.p)) return false;
    if (e.insert != f.insert) return e.insert;
    return e.seg < f.seg;
  });

  using Order = std::set<size_t, Below>;
  Order order(Below{&segs});
  std::vector<Order::iterator> where(in.size(), order.end());
  std::optional<std::pair<size_t, size_t>> found;
  auto test = [&](Order::iterator x, Order::iterator y) {
    if (x == order.end() || y == order.end() || found) return;
    if (meet(*x, *y)) found = std::minmax(*x, *y);
  };
  for (const Event& e : events) {
    if (e.insert) {
      auto it = order.insert(e.seg).first;
      where[e.seg] = it;
      if (it != order.begin()) test(std::prev(it), it);
      test(it, std::next(it));
    } else {
      auto it = where[e.seg];
      auto above = std::next(it);
      if (it != order.begin()) test(std::prev(it), above);
      order.erase(it);
    }
    if (found) return found;
  }
  return std::nullopt;
}

} // namespace lcnp
