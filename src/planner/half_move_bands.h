// An exact Dijkstra open list that never sorts: unsorted bands half the cheapest move wide.
// A*'s backward pass over cells and D* Lite's potential both use it.
#pragma once

#include <algorithm>
#include <bit>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace dmiasim {

/// The open list of a Dijkstra whose every move costs at least `cheapest` > 0: a ring of unsorted
/// bands of width cheapest / 2, drained in order, each band last in, first out. Exact, though no
/// band is sorted: an item popped from the band being drained is final, since whatever could still
/// lower it lies at least one cheapest move below it, in an earlier band (half a move wide, so that
/// no rounding of key / width moves a successor into the band it came from). The labels are then
/// those a sorted Dijkstra gives, to the bit: each is the least, over the item's neighbours, of a
/// neighbour's final label plus the same sums, and a minimum does not depend on the order it is
/// taken in. An item pushed again at a lower key leaves an older copy behind: the caller skips
/// the copies of an item it has already settled.
template <class Item>
class HalfMoveBands {
 public:
  /// The most bands one move may span (a ring of more would cost more than sorting).
  static constexpr double kMaxSpan = 4096.0;

  /// The ring slots needed when moves cost from `cheapest` to `dearest`, or 0 when these bands
  /// do not apply (a move that costs nothing, or one spanning more than kMaxSpan bands).
  static std::size_t ring_slots(double cheapest, double dearest) {
    const double width = cheapest / 2.0;
    if (!(width > 0.0)) return 0;
    const double span = dearest / width + 3.0;
    if (!(span <= kMaxSpan)) return 0;
    return std::bit_ceil(static_cast<std::size_t>(span));
  }

  /// `ring`: the caller's storage, kept across searches, at least ring_slots() long (a power of
  /// two); its bands are cleared by start().
  HalfMoveBands(std::vector<std::vector<Item>>& ring, double cheapest)
      : slots_(ring.data()), size_(ring.size()), mask_(ring.size() - 1), per_band_(1.0 / (cheapest / 2.0)) {
    assert(std::has_single_bit(ring.size()));
  }

  /// Empties the bands; keys below `key0` are not pushed afterwards.
  void start(double key0) {
    cur_ = static_cast<std::int64_t>(key0 * per_band_);
    count_ = 0;
    std::for_each(slots_, slots_ + size_, [](std::vector<Item>& b) { b.clear(); });
  }
  bool empty() const { return count_ == 0; }
  [[gnu::always_inline]] void push(double key, const Item& item) {
    const std::int64_t b = std::max(cur_, static_cast<std::int64_t>(key * per_band_));
    assert(b - cur_ <= static_cast<std::int64_t>(mask_));
    at(b).push_back(item);
    ++count_;
  }
  /// The last item pushed into the lowest band that holds one (not empty()).
  [[gnu::always_inline]] Item pop() {
    std::vector<Item>* b = &at(cur_);
    while (b->empty()) b = &at(++cur_);
    const Item it = b->back();
    b->pop_back();
    --count_;
    return it;
  }

 private:
  std::vector<Item>& at(std::int64_t b) { return slots_[static_cast<std::size_t>(b) & mask_]; }
  std::vector<Item>* slots_;
  std::size_t size_, mask_;
  double per_band_;
  std::int64_t cur_ = 0;  // the band being drained
  std::size_t count_ = 0;
};

}  // namespace dmiasim
