#include "planner/dstar_lite/key_queue.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "core/rng.h"

namespace dmiasim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The reference: the queued states' keys in a std::set ordered as D* Lite orders them, (k1, k2,
// state), and each state's current key.
struct Reference {
  std::set<std::tuple<double, double, std::uint32_t>> order;
  std::map<std::uint32_t, std::pair<double, double>> key;

  void set(std::uint32_t s, double k1, double k2) {
    remove(s);
    order.insert({k1, k2, s});
    key[s] = {k1, k2};
  }
  void remove(std::uint32_t s) {
    const auto it = key.find(s);
    if (it == key.end()) return;
    order.erase({it->second.first, it->second.second, s});
    key.erase(it);
  }
};

// The queue's predicate: an entry is live iff it carries its state's current key.
struct RefLive {
  const Reference* ref = nullptr;
  template <class E>
  bool operator()(const E& e) const {
    const auto it = ref->key.find(e.state);
    return it != ref->key.end() && it->second.first == e.k1 && it->second.second == e.k2;
  }
};
using Queue = KeyQueue<RefLive>;

// Pops the queue empty, each top checked against the reference's least entry.
void expect_drains_in_order(Queue& q, Reference& ref) {
  while (const auto* top = q.top()) {
    ASSERT_FALSE(ref.order.empty());
    ASSERT_EQ(std::make_tuple(top->k1, top->k2, top->state), *ref.order.begin());
    const std::uint32_t top_state = top->state;
    q.pop();
    ref.remove(top_state);
  }
  EXPECT_TRUE(ref.order.empty());
}

// Keys from a few values (exact ties in k1, in k2 and in both), from a continuum, and inf.
double draw(Rng& rng, double base) {
  switch (rng.uniform_int(0, 5)) {
    case 0: return base + rng.uniform_int(0, 3);
    case 1: return base + 0.1 * rng.uniform_int(0, 30);
    case 2: return base;
    case 3: return rng.uniform() < 0.05 ? kInf : base + 5.0 * rng.uniform();
    case 4: return base + std::ldexp(1.0, -40) * rng.uniform_int(0, 4);  // a few ulps apart
    default: return 0.0;
  }
}

// Random operations against the reference: sets (new states and new keys for queued ones, keys
// above and below the current minimum), removals (the entry goes stale), pops and whole
// re-keyings. The queue's top must be the reference's least key whenever it is asked.
void run_random(std::uint64_t seed, int states, int ops, bool rising) {
  Rng rng(seed, "test.key_queue");
  Reference ref;
  Queue q;
  q.attach(RefLive{&ref});
  double floor = 0.0;  // the last popped k1 (the keys of a search rise above it)
  long pops = 0, below = 0;
  for (int i = 0; i < ops; ++i) {
    const std::string where = "seed " + std::to_string(seed) + " op " + std::to_string(i);
    const int op = rng.uniform_int(0, 9);
    const auto s = static_cast<std::uint32_t>(rng.uniform_int(0, states - 1));
    if (op <= 4) {
      double base = floor;
      if (!rising || rng.uniform() < 0.1) base = std::max(0.0, floor - 3.0 * rng.uniform());
      const double k1 = draw(rng, base), k2 = draw(rng, 0.5 * base);
      if (k1 < floor) ++below;
      q.set(s, {k1, k2});
      ref.set(s, k1, k2);
    } else if (op == 5) {
      ref.remove(s);
    } else if (op == 6 && rng.uniform() < 0.05) {
      // Re-key everything: k1 raised by a per-state amount, as k_m and a new start do.
      auto fn = [](std::uint32_t st, double k2) {
        return QueueKey{k2 + 0.25 * static_cast<double>(st % 7), k2};
      };
      q.rekey(fn);
      Reference next;
      for (const auto& [st, k] : ref.key) next.set(st, k.second + 0.25 * static_cast<double>(st % 7), k.second);
      ref = next;  // the same object: the queue's predicate follows
    } else {
      const auto* top = q.top();
      ASSERT_EQ(top == nullptr, ref.order.empty()) << where;
      if (top) {
        const auto& [k1, k2, st] = *ref.order.begin();
        ASSERT_EQ(top->k1, k1) << where;
        ASSERT_EQ(top->k2, k2) << where;
        ASSERT_EQ(top->state, st) << where;
        floor = k1;
        q.pop();
        ref.remove(st);
        ++pops;
      }
    }
  }
  // Drain: the whole order.
  expect_drains_in_order(q, ref);
  EXPECT_GT(pops, ops / 20);
  EXPECT_GT(below, 0) << "no key came below the last minimum";
}

TEST(KeyQueue, AgreesWithAnOrderedSetOnRisingKeys) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) run_random(seed, 200, 20000, true);
}

TEST(KeyQueue, AgreesWithAnOrderedSetOnAnyKeys) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) run_random(seed, 50, 20000, false);
}

// A Dijkstra-like use, as ComputeShortestPath makes of it: pop the least, push keys at or above
// it (many exact ties in k1 with different k2, and equal keys on different states), a few just
// below it (rounding). The queue must give the keys in the reference's order; most stay in the
// radix part.
TEST(KeyQueue, SearchPatternWithTiesAndRoundingBelow) {
  Rng rng(5, "test.key_queue.search");
  constexpr int kStates = 5000;
  Reference ref;
  Queue q;
  q.attach(RefLive{&ref});
  q.set(0, {10.0, 0.0});
  ref.set(0, 10.0, 0.0);
  long popped = 0;
  double last_k1 = 0.0;
  while (const auto* top = q.top()) {
    const auto want = *ref.order.begin();
    ASSERT_EQ(std::make_tuple(top->k1, top->k2, top->state), want) << "pop " << popped;
    const double base1 = top->k1, base2 = top->k2;
    last_k1 = base1;
    q.pop();
    ref.remove(std::get<2>(want));
    if (++popped > 40000) break;
    for (int j = 0; j < 2; ++j) {
      const auto s = static_cast<std::uint32_t>(rng.uniform_int(0, kStates - 1));
      double k1 = base1 + (rng.uniform() < 0.4 ? 0.0 : static_cast<double>(rng.uniform_int(1, 2)));
      if (rng.uniform() < 0.02) k1 = std::nextafter(base1, 0.0);  // an ulp below the minimum
      const double k2 = base2 + (rng.uniform() < 0.2 ? 0.0 : 1.0 + 0.5 * rng.uniform_int(0, 2));
      q.set(s, {k1, k2});
      ref.set(s, k1, k2);
    }
  }
  EXPECT_GT(popped, 1000);
  EXPECT_GT(last_k1, 10.0);
}

// Keys that differ only in the last bits of k1 (up to about 600 ulps apart), or not at all in
// k1 and anywhere in k2: the highest digit where a key and the last minimum differ then falls on
// both sides of the boundary between the two 64-bit words of the 128-bit key (k1's lowest byte,
// k2's highest), where a digit is read from the other word. The order must stay the reference's.
TEST(KeyQueue, KeysThatDifferAcrossTheWordBoundary) {
  Rng rng(11, "test.key_queue.word_boundary");
  constexpr int kStates = 3000;
  auto ulps_above = [](double x, int n) {
    for (int i = 0; i < n; ++i) x = std::nextafter(x, kInf);
    return x;
  };
  const double k2_values[] = {0.0, 1e-300, 0.75, 3.0, 1e10, 1e300};
  Reference ref;
  Queue q;
  q.attach(RefLive{&ref});
  q.set(0, {100.0, 0.0});
  ref.set(0, 100.0, 0.0);
  long popped = 0, pushed = 0;
  while (const auto* top = q.top()) {
    const auto want = *ref.order.begin();
    ASSERT_EQ(std::make_tuple(top->k1, top->k2, top->state), want) << "pop " << popped;
    const double base1 = top->k1;
    q.pop();
    ref.remove(std::get<2>(want));
    if (++popped > 30000) break;
    for (int j = 0; j < 2; ++j) {
      const auto s = static_cast<std::uint32_t>(rng.uniform_int(0, kStates - 1));
      const double k1 = rng.uniform() < 0.3 ? base1 : ulps_above(base1, rng.uniform_int(1, 600));
      const double k2 = rng.uniform() < 0.5 ? k2_values[rng.uniform_int(0, 5)]
                                            : ulps_above(k2_values[rng.uniform_int(0, 5)], rng.uniform_int(0, 300));
      q.set(s, {k1, k2});
      ref.set(s, k1, k2);
      ++pushed;
    }
  }
  EXPECT_GT(popped, 1000);
  EXPECT_GT(pushed, 2000);
}

// rekey() leaves stale entries in place (they stay stale) until the queue has doubled since it
// last dropped them; then it drops them. Either way the order afterwards is exact.
TEST(KeyQueue, RekeyDropsStaleEntriesOnlyOnceTheQueueHasGrown) {
  Rng rng(9, "test.key_queue.rekey");
  Reference ref;
  Queue q;
  q.attach(RefLive{&ref});
  auto fn = [](std::uint32_t st, double k2) { return QueueKey{k2 + 0.5 * static_cast<double>(st % 3), k2}; };
  auto rekey_ref = [&]() {
    Reference next;
    for (const auto& [st, k] : ref.key) next.set(st, k.second + 0.5 * static_cast<double>(st % 3), k.second);
    ref = next;
  };
  for (std::uint32_t s = 0; s < 100; ++s) {
    const double k2 = rng.uniform_int(0, 50);
    q.set(s, {k2, k2});
    ref.set(s, k2, k2);
  }
  q.rekey(fn);  // 100 entries: below the threshold, nothing is stale anyway
  rekey_ref();
  EXPECT_EQ(q.size(), 100u);
  for (int i = 0; i < 300; ++i) {  // 300 new keys: 300 stale entries, still below the threshold
    const auto s = static_cast<std::uint32_t>(rng.uniform_int(0, 99));
    const double k2 = rng.uniform_int(0, 50);
    q.set(s, {k2, k2});
    ref.set(s, k2, k2);
  }
  q.rekey(fn);
  rekey_ref();
  EXPECT_EQ(q.size(), 400u) << "a small queue keeps its stale entries";
  for (int i = 0; i < 10000; ++i) {
    const auto s = static_cast<std::uint32_t>(rng.uniform_int(0, 99));
    const double k2 = rng.uniform_int(0, 50) + 0.25 * rng.uniform_int(0, 3);
    q.set(s, {k2, k2});
    ref.set(s, k2, k2);
  }
  q.rekey(fn);
  rekey_ref();
  // 10,400 entries before; the live ones are the 100 current keys and the older entries that
  // happen to carry the same key (the predicate cannot tell those apart).
  EXPECT_LT(q.size(), 1000u) << "grown past twice its clean size, the queue drops its stale entries";
  EXPECT_GE(q.size(), 100u);
  expect_drains_in_order(q, ref);
}

// A repair's pattern: the radix part's minimum has risen far, then thousands of keys come below
// it. The low part takes them and, grown to a good share of the queue, is merged into a fresh
// radix heap; the order stays exact throughout.
// An entry is current while no next_epoch() came after it was queued (or re-keyed); a merge of
// the low part moves entries but keeps their epochs.
TEST(KeyQueue, EntriesAreCurrentUntilTheNextEpochAndAgainAfterARekey) {
  Reference ref;
  Queue q;
  q.attach(RefLive{&ref});
  q.set(1, {5.0, 5.0});
  ref.set(1, 5.0, 5.0);
  ASSERT_NE(q.top(), nullptr);
  EXPECT_TRUE(q.current(*q.top()));
  q.next_epoch();
  EXPECT_FALSE(q.current(*q.top())) << "queued before the epoch changed";
  q.set(2, {1.0, 1.0});  // below the last minimum: into the low part
  ref.set(2, 1.0, 1.0);
  ASSERT_EQ(q.top()->state, 2u);
  EXPECT_TRUE(q.current(*q.top()));
  q.merge_low();
  ASSERT_EQ(q.top()->state, 2u);
  EXPECT_TRUE(q.current(*q.top())) << "the merge keeps the epoch";
  q.pop();
  ref.remove(2);
  ASSERT_EQ(q.top()->state, 1u);
  EXPECT_FALSE(q.current(*q.top()));
  q.rekey([](std::uint32_t, double k2) { return QueueKey{k2 + 1.0, k2}; });
  ref.set(1, 6.0, 5.0);
  ASSERT_NE(q.top(), nullptr);
  EXPECT_TRUE(q.current(*q.top())) << "a re-keyed entry has the current key";
  EXPECT_EQ(q.top()->k1, 6.0);
  expect_drains_in_order(q, ref);
}

// next_hint() names the entry that pops next when nothing is queued in between: the next of a
// run of equal keys, or nothing when the top is the only least key.
TEST(KeyQueue, NextHintIsTheEntryThatFollowsTheTop) {
  Reference ref;
  Queue q;
  q.attach(RefLive{&ref});
  for (std::uint32_t s : {7u, 3u, 5u}) {
    q.set(s, {2.0, 1.0});
    ref.set(s, 2.0, 1.0);
  }
  q.set(9, {4.0, 1.0});
  ref.set(9, 4.0, 1.0);
  std::vector<std::uint32_t> order;
  while (const auto* top = q.top()) {
    const auto* hint = q.next_hint();
    const std::uint32_t s = top->state;
    order.push_back(s);
    q.pop();
    ref.remove(s);
    const auto* next = q.top();
    if (hint) {
      ASSERT_NE(next, nullptr);
      EXPECT_EQ(hint->state, next->state);
    }
    if (s == 7u) {
      EXPECT_EQ(hint, nullptr) << "the last of the tied keys: the next one is not at hand";
    }
  }
  EXPECT_EQ(order, (std::vector<std::uint32_t>{3, 5, 7, 9}));
}

TEST(KeyQueue, ManyKeysBelowAreMergedBack) {
  constexpr std::uint32_t kStates = 20000;
  Reference ref;
  Queue q;
  q.attach(RefLive{&ref});
  for (std::uint32_t s = 0; s < 2000; ++s) {
    q.set(s, {100.0 + s, 1.0});
    ref.set(s, 100.0 + s, 1.0);
  }
  ASSERT_EQ(q.top()->k1, 100.0);  // last is now 100
  std::size_t most_low = 0;
  for (std::uint32_t s = 2000; s < kStates; ++s) {
    const double k1 = 50.0 - 0.001 * (s % 1000);
    q.set(s, {k1, 2.0});
    ref.set(s, k1, 2.0);
    most_low = std::max(most_low, q.low_size());
  }
  EXPECT_GT(most_low, 1000u);
  EXPECT_LT(q.low_size(), most_low) << "the low part was never merged back";
  EXPECT_EQ(q.size(), ref.order.size());
  expect_drains_in_order(q, ref);
}

// merge_low() folds the low part into the radix heap: afterwards the low part is empty, the entries
// are all still there (stale ones too, the queue not having grown since the last clean-up), the
// order is the same, and keys at or above the new minimum go to the radix heap again.
TEST(KeyQueue, MergeLowEmptiesTheLowPartAndKeepsTheOrder) {
  Reference ref;
  Queue q;
  q.attach(RefLive{&ref});
  for (std::uint32_t s = 0; s < 300; ++s) {
    q.set(s, {200.0 + 0.5 * s, 3.0});
    ref.set(s, 200.0 + 0.5 * s, 3.0);
  }
  ASSERT_EQ(q.top()->k1, 200.0);               // last is now 200
  for (std::uint32_t s = 300; s < 600; ++s) {  // a repair's keys: below last
    const double k1 = 120.0 + 0.25 * static_cast<double>(s % 97), k2 = 1.0 + static_cast<double>(s % 5);
    q.set(s, {k1, k2});
    ref.set(s, k1, k2);
  }
  ref.remove(17);  // one entry goes stale
  ASSERT_EQ(q.low_size(), 300u);
  const std::size_t before = q.size();
  q.merge_low();
  EXPECT_EQ(q.low_size(), 0u);
  EXPECT_EQ(q.size(), before);
  q.merge_low();  // nothing left to merge: no change
  EXPECT_EQ(q.size(), before);
  // Keys above the merged minimum (120) go to the radix heap, not to the low part.
  for (std::uint32_t s = 600; s < 650; ++s) {
    q.set(s, {121.0 + s % 7, 2.0});
    ref.set(s, 121.0 + s % 7, 2.0);
  }
  EXPECT_EQ(q.low_size(), 0u);
  expect_drains_in_order(q, ref);
}

}  // namespace
}  // namespace dmiasim
