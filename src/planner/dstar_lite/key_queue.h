// D* Lite's open list: an exact priority queue on (k1, k2, state) that is cheap when the keys it
// hands out rise, as they do within one ComputeShortestPath (the keys of expanded vertices do not
// decrease, Koenig & Likhachev 2002), and correct whatever the keys do.
//
// The main part is a radix heap (Ahuja, Mehlhorn, Orlin & Tarjan 1990) on the 128-bit number
// bits(k1) : bits(k2); for non-negative doubles the order of the bit patterns is the order of the
// values, so it orders exactly as (k1, k2) do, with no quantum. Its digits are 8 bits wide (16
// levels of 256 buckets) rather than one: an entry whose highest digit differing from `last` (the
// last minimum it produced) is digit L, and whose digit L is v, sits in bucket (L, v); bucket 0
// holds those equal to `last`, kept sorted by state so that equal keys leave lowest state first.
// Buckets in the order (L, v) hold ever larger keys, and an entry moves at most once per level: on
// D* Lite's keys (doubles that differ far down their mantissas) 4-bit digits made about 40% fewer
// moves than the binary radix heap in the closed loop's repairs, and 8-bit ones cut the queue's
// instructions in warehouse's first plan by a further 18% (callgrind; the CPU time stayed the
// same: that plan waits on memory, see docs/benchmarks.md). When
// bucket 0 runs dry, the lowest non-empty bucket's minimum (each bucket keeps the least key pushed
// into it, so no scan finds it) becomes `last`, and its entries fall into lower buckets: each entry
// moves only downwards, a few times in all, through memory read once and in order (no sift through
// a large heap, no positions to write back).
//
// A key below `last` (rounding puts a few there during a search; a repair after the map changed
// or the robot moved puts many) goes to a small binary heap instead, the low part; the queue's
// minimum is the lesser of the two parts' minima, so the order stays exact. When the low part
// grows to a good share of the queue, both parts are merged into a fresh radix heap; merge_low()
// does so on demand (D* Lite calls it when a search begins: the keys the changes and the moved
// start queued lie below `last`, and those the repair queues after them rise from there, so
// without the merge the whole repair would go through the binary heap).
//
// Entries are not moved when a key changes: set() appends a new entry and the old one is left to
// be recognised as stale by the caller's predicate Live (an entry is live iff live(entry)), and
// dropped when it comes to the top. D* Lite needs no storage for it: a state is queued iff it is
// inconsistent, and an entry is live iff its k2 is the state's min(g, rhs) (see dstar_lite.cc).
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <type_traits>
#include <vector>

namespace dmiasim {

/// D* Lite's key [k1; k2].
struct QueueKey {
  double k1, k2;
};

template <class Live>
class KeyQueue {
 public:
  using Key = QueueKey;
  struct Entry {
    double k1, k2;
    std::uint32_t state;
    std::uint32_t epoch;  // the queue's epoch when the key was computed (in what was padding)
  };

  /// Starts empty; live(entry) tells the live entries from the stale ones from now on.
  void attach(Live live) {
    live_ = live;
    clear();
  }

  /// Drops every entry.
  void clear() {
    zero_.clear();
    for (std::size_t b = 1; b < kBuckets; ++b) {
      while (head_[b] != kNone) free_chunk(b);
    }
    low_.clear();
    mask_.fill(0);
    min_.fill(kNoKey);
    radix_count_ = 0;
    last_ = 0;
    clean_size_ = 0;
  }

  /// Queues an entry for s with key (k1, k2); the caller's predicate decides which of a state's
  /// entries are live. Keys must be >= 0 (not NaN).
  void set(std::uint32_t s, Key k) {
    assert(k.k1 >= 0.0 && k.k2 >= 0.0);
    insert({k.k1 + 0.0, k.k2 + 0.0, s, epoch_});  // + 0.0: a -0.0 becomes +0.0 (its bits would sort last)
  }

  /// The caller's keys change from now on (D* Lite: the start moved, k_m grew): entries queued
  /// before are of an older epoch, and only those can carry an out-of-date key.
  void next_epoch() { ++epoch_; }
  /// Whether e's key was computed in the current epoch (after the last next_epoch() or rekey()).
  bool current(const Entry& e) const { return e.epoch == epoch_; }

  /// The least live entry by (k1, k2, state), nullptr when none is queued. Valid until the next
  /// call that changes the queue.
  const Entry* top() {
    for (;;) {
      if (zero_.empty() && radix_count_ > 0) redistribute();
      const Entry* a = zero_.empty() ? nullptr : &zero_.back();
      const Entry* b = low_.empty() ? nullptr : &low_.front();
      if (!a && !b) return nullptr;
      top_low_ = b && (!a || less(*b, *a));
      const Entry* e = top_low_ ? b : a;
      if (live_(*e)) return e;
      drop_top();  // stale
    }
  }

  /// Removes the entry top() returned.
  void pop() { drop_top(); }

  /// After top(): an entry that is likely to come next (the next of bucket 0, which holds the
  /// radix part's least keys), nullptr when none is at hand. A hint for prefetching only: it may
  /// be stale, or overtaken by a key queued meanwhile.
  const Entry* next_hint() const {
    if (top_low_) return zero_.empty() ? nullptr : &zero_.back();
    return zero_.size() >= 2 ? &zero_[zero_.size() - 2] : nullptr;
  }

  /// Every entry's key replaced by key_of(state, k2) (a Key) and the radix heap rebuilt from the
  /// least key. A stale entry stays stale, so telling them apart (a look at every entry's state,
  /// a cache miss each) is left to top(), except when the queue has doubled since the last time
  /// stale entries were dropped here: then they are, which bounds the stale entries a long run
  /// can pile up at no more than O(1) amortised work per entry.
  template <class F>
  void rekey(F&& key_of) {
    const bool drop = size() > 2 * clean_size_ + kRebuildLowMin;
    rebuild([&](Entry& e) {
      if (drop && !live_(e)) return false;
      const Key k = key_of(e.state, e.k2);
      e.k1 = k.k1 + 0.0;
      e.k2 = k.k2 + 0.0;
      e.epoch = epoch_;
      return true;
    });
    if (drop) clean_size_ = size();
  }

  /// The low part merged into the radix heap, from the least key; stale entries are dropped as in
  /// rekey(). Nothing to do when the low part is empty.
  void merge_low() {
    if (low_.empty()) return;
    const bool drop = size() > 2 * clean_size_ + kRebuildLowMin;
    rebuild([&](Entry& e) { return !drop || live_(e); });
    if (drop) clean_size_ = size();
  }
  /// Entries held, stale ones included.
  std::size_t size() const { return radix_count_ + low_.size(); }
  /// Entries held in the low part (keys that were below `last` when they came).
  std::size_t low_size() const { return low_.size(); }

 private:
  __extension__ typedef unsigned __int128 U128;
  static constexpr std::size_t kRebuildLowMin = 4096;  // low part sizes never merged
  static constexpr int kDigitBits = 8;
  static constexpr std::size_t kDigits = std::size_t{1} << kDigitBits;     // buckets per level
  static constexpr std::size_t kBuckets = 1 + 128 / kDigitBits * kDigits;  // bucket 0 and (L, v) at 1 + L * 256 + v
  static constexpr std::size_t kMaskWords = (kBuckets + 63) / 64;
  // Buckets 1.. are stacks of fixed chunks from one pool: a bucket that is emptied gives its
  // chunks back as it is read, and the next pushes reuse them while they are in cache (no vector
  // growth copying entries, no fresh pages).
  static constexpr std::uint32_t kChunk = 512;  // entries per chunk
  static constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

  std::uint32_t new_chunk() {
    if (free_.empty()) {
      chunks_.push_back(std::make_unique<Entry[]>(kChunk));
      next_.push_back(kNone);
      return static_cast<std::uint32_t>(chunks_.size() - 1);
    }
    const std::uint32_t c = free_.back();
    free_.pop_back();
    return c;
  }
  // Bucket b's head chunk back to the pool.
  void free_chunk(std::size_t b) {
    const std::uint32_t c = head_[b];
    head_[b] = next_[c];
    fill_[b] = kChunk;  // every chunk below the head is full (or, with none, the next push takes one)
    free_.push_back(c);
  }
  // Entry e with key x into bucket b > 0, its minimum kept.
  void push_bucket(std::size_t b, const Entry& e, U128 x) {
    min_[b] = std::min(min_[b], x);
    mark(b);
    if (fill_[b] == kChunk) {
      const std::uint32_t c = new_chunk();
      next_[c] = head_[b];
      head_[b] = c;
      fill_[b] = 0;
    }
    chunks_[head_[b]][fill_[b]++] = e;
  }
  // f(entry) for every entry of bucket b (head chunk first).
  template <class F>
  void for_each_in(std::size_t b, F&& f) const {
    std::uint32_t n = fill_[b];
    for (std::uint32_t c = head_[b]; c != kNone; c = next_[c], n = kChunk) {
      const Entry* e = chunks_[c].get();
      for (std::uint32_t i = 0; i < n; ++i) f(e[i]);
    }
  }

  static constexpr std::array<std::uint32_t, kBuckets> filled(std::uint32_t v) {
    std::array<std::uint32_t, kBuckets> a{};
    a.fill(v);
    return a;
  }
  static constexpr U128 kNoKey = ~U128{0};
  static constexpr std::array<U128, kBuckets> filled_keys() {
    std::array<U128, kBuckets> a{};
    a.fill(kNoKey);
    return a;
  }
  static U128 key128(const Entry& e) {
    return (static_cast<U128>(std::bit_cast<std::uint64_t>(e.k1)) << 64) | std::bit_cast<std::uint64_t>(e.k2);
  }
  static bool less(const Entry& a, const Entry& b) {
    if (a.k1 != b.k1) return a.k1 < b.k1;
    if (a.k2 != b.k2) return a.k2 < b.k2;
    return a.state < b.state;
  }
  // For the low part's std:: heap functions: a max-heap on "later" (a type, so that it inlines).
  struct Later {
    bool operator()(const Entry& a, const Entry& b) const { return less(b, a); }
  };

  /// 0 if x == last_, else 1 + the index of the highest bit where they differ (x >= last_).
  std::size_t bucket_of(U128 x) const {
    const U128 d = x ^ last_;
    const auto hi = static_cast<std::uint64_t>(d >> 64), lo = static_cast<std::uint64_t>(d);
    int bit;  // the highest bit where x and last_ differ
    if (hi) {
      bit = 127 - std::countl_zero(hi);
    } else if (lo) {
      bit = 63 - std::countl_zero(lo);
    } else {
      return 0;
    }
    const int level = bit / kDigitBits;
    const int shift = level * kDigitBits;
    const std::uint64_t word = shift >= 64 ? static_cast<std::uint64_t>(x >> 64) : static_cast<std::uint64_t>(x);
    const auto digit = static_cast<std::size_t>((word >> (shift & 63)) & (kDigits - 1));
    return 1 + static_cast<std::size_t>(level) * kDigits + digit;
  }

  void mark(std::size_t b) { mask_[b / 64] |= std::uint64_t{1} << (b % 64); }

  // Bucket 0 is sorted by state, lowest last (it is popped from the back). Equal keys are rare
  // beyond a handful (mirror-image turns into one cell), so insertion is a short shift.
  void insert_zero(const Entry& e) {
    std::vector<Entry>& z = zero_;
    z.push_back(e);
    std::size_t i = z.size() - 1;
    while (i > 0 && z[i - 1].state < e.state) {
      z[i] = z[i - 1];
      --i;
    }
    z[i] = e;
  }

  void insert(const Entry& e) {
    const U128 x = key128(e);
    if (x < last_) {
      low_.push_back(e);
      std::push_heap(low_.begin(), low_.end(), Later{});
      if (low_.size() > kRebuildLowMin && low_.size() > radix_count_ / 2) {
        rebuild([](Entry&) { return true; });  // the low part has become the queue: one radix heap again
      }
      return;
    }
    ++radix_count_;
    const std::size_t b = bucket_of(x);
    if (b == 0) {
      insert_zero(e);
      return;
    }
    push_bucket(b, e, x);
  }

  // Bucket 0 is empty and the radix part is not: the lowest non-empty bucket gives the new last_.
  void redistribute() {
    std::size_t w = 0;
    while (mask_[w] == 0) ++w;
    const std::size_t b = w * 64 + static_cast<std::size_t>(std::countr_zero(mask_[w]));
    assert(b > 0 && b < kBuckets && head_[b] != kNone);
    last_ = min_[b];
    min_[b] = kNoKey;
    mask_[w] &= ~(std::uint64_t{1} << (b % 64));
    // Chunk by chunk, each given back once read: the entries go to buckets of lower levels (they
    // agree with the new last_ on bucket b's digit and all above it), which may take the chunks
    // freed before. The other buckets keep their meaning: the new last_ agrees with the old one
    // above b's level, and buckets (L, v') of b's level L with a digit v' below b's are empty.
    std::uint32_t n = fill_[b];
    while (head_[b] != kNone) {
      const std::uint32_t c = head_[b];
      head_[b] = next_[c];
      const Entry* e = chunks_[c].get();
      for (std::uint32_t i = 0; i < n; ++i) {
        const U128 x = key128(e[i]);
        const std::size_t to = bucket_of(x);
        if (to == 0) {
          zero_.push_back(e[i]);
        } else {
          push_bucket(to, e[i], x);
        }
      }
      free_.push_back(c);  // only now: a push above may take a chunk from the pool
      n = kChunk;
    }
    fill_[b] = kChunk;
    if (zero_.size() > 1) {
      std::sort(zero_.begin(), zero_.end(), [](const Entry& x, const Entry& y) { return x.state > y.state; });
    }
  }

  void drop_top() {
    if (top_low_) {
      std::pop_heap(low_.begin(), low_.end(), Later{});
      low_.pop_back();
    } else {
      zero_.pop_back();
      --radix_count_;
    }
  }

  // Every entry that keep(e) keeps (it may change e's key) into one radix heap from the least.
  template <class Keep>
  void rebuild(Keep&& keep) {
    std::vector<Entry>& all = scratch_;  // kept between calls: no fresh pages to fault in each time
    all.clear();
    all.reserve(size());
    all.insert(all.end(), low_.begin(), low_.end());
    all.insert(all.end(), zero_.begin(), zero_.end());
    for (std::size_t b = 1; b < kBuckets; ++b) for_each_in(b, [&](const Entry& e) { all.push_back(e); });
    std::size_t kept = 0;
    U128 least = std::numeric_limits<U128>::max();
    for (Entry& e : all) {
      if (!keep(e)) continue;
      least = std::min(least, key128(e));
      all[kept++] = e;
    }
    all.resize(kept);
    const std::size_t clean = clean_size_;
    clear();
    clean_size_ = clean;
    last_ = kept > 0 ? least : 0;
    for (const Entry& e : all) insert(e);
    all.clear();
  }

  Live live_{};
  std::vector<Entry> zero_;  // bucket 0: keys equal to last_, sorted by state, lowest last
  std::array<std::uint32_t, kBuckets> head_ = filled(kNone);   // bucket b's newest chunk (kNone: empty)
  std::array<std::uint32_t, kBuckets> fill_ = filled(kChunk);  // entries in that chunk
  std::vector<std::unique_ptr<Entry[]>> chunks_;
  std::vector<std::uint32_t> next_;  // per chunk: the next (older, full) chunk of its bucket
  std::vector<std::uint32_t> free_;  // chunks in no bucket
  std::vector<Entry> low_;  // a binary heap (std::push_heap order "later"): keys that came below last_
  std::array<std::uint64_t, kMaskWords> mask_{};    // bit b: bucket b > 0 is not empty
  std::array<U128, kBuckets> min_ = filled_keys();  // per bucket b > 0: its least key (kNoKey: empty)
  std::size_t radix_count_ = 0;              // entries in bucket_
  U128 last_ = 0;
  bool top_low_ = false;  // where top()'s entry is
  std::uint32_t epoch_ = 0;     // see next_epoch()
  std::vector<Entry> scratch_;  // rebuild()'s copy of the entries
  std::size_t clean_size_ = 0;  // size() after the last rekey() that dropped the stale entries
};

}  // namespace dmiasim
