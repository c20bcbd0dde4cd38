#include "image/frame_deflate.h"

#include <libdeflate.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstring>

namespace dmiasim::image {
namespace {

// ---- RFC 1951 tables -------------------------------------------------------------------------

constexpr int kMaxMatch = 258;
constexpr std::size_t kMaxDistance = 32768;
constexpr int kLitLenSymbols = 286;  // 0-255 literals, 256 end of block, 257-285 lengths
constexpr int kDistSymbols = 30;
constexpr int kEndOfBlock = 256;
constexpr int kMaxCodeBits = 15;     // literal/length and distance codes
constexpr int kMaxCodeLengthBits = 7;  // the code-length code

constexpr std::array<std::uint16_t, 29> kLenBase = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
                                                    31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
constexpr std::array<std::uint8_t, 29> kLenExtra = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                                    2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
constexpr std::array<std::uint16_t, 30> kDistBase = {1,   2,   3,   4,   5,   7,    9,    13,   17,   25,
                                                     33,  49,  65,  97,  129, 193,  257,  385,  513,  769,
                                                     1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
constexpr std::array<std::uint8_t, 30> kDistExtra = {0, 0, 0, 0, 1, 1, 2, 2,  3,  3,  4,  4,  5,  5,  6,
                                                     6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};
// The order in which the code-length code's lengths are sent (RFC 1951 3.2.7).
constexpr std::array<std::uint8_t, 19> kCodeLengthOrder = {16, 17, 18, 0, 8, 7, 9, 6, 10, 5, 11, 4, 12, 3, 13, 2, 14, 1, 15};

/// Match length (3..258) -> index into kLenBase (symbol 257 + index).
struct LengthTable {
  std::array<std::uint8_t, kMaxMatch + 1> index{};
  LengthTable() {
    for (std::size_t s = 0; s < kLenBase.size(); ++s) {
      const int last = s + 1 == kLenBase.size() ? kMaxMatch : kLenBase[s] + (1 << kLenExtra[s]) - 1;
      for (int l = kLenBase[s]; l <= last; ++l) index[static_cast<std::size_t>(l)] = static_cast<std::uint8_t>(s);
    }
  }
};
const LengthTable kLengths;

/// Distance (1..32768) -> symbol (0..29), as zlib does it: distances up to 256 directly, the
/// larger ones by (d - 1) >> 7.
struct DistanceTable {
  std::array<std::uint8_t, 512> symbol{};
  DistanceTable() {
    for (int s = 0; s < 30; ++s) {
      const int first = kDistBase[static_cast<std::size_t>(s)], last = first + (1 << kDistExtra[static_cast<std::size_t>(s)]) - 1;
      for (int d = first; d <= last; ++d) {
        if (d <= 256) symbol[static_cast<std::size_t>(d) - 1] = static_cast<std::uint8_t>(s);
        else symbol[256 + (static_cast<std::size_t>(d - 1) >> 7)] = static_cast<std::uint8_t>(s);
      }
    }
  }
  int operator()(std::size_t d) const { return symbol[d <= 256 ? d - 1 : 256 + ((d - 1) >> 7)]; }
};
const DistanceTable kDistanceSymbol;

// ---- Huffman codes -------------------------------------------------------------------------

/// Code lengths of at most `limit` bits for `n` symbols with frequencies `freq` (0 = unused).
/// Always at least two codes (a lone symbol gets a partner), so every code is complete, which
/// the code-length code requires and inflaters accept for the others. Deterministic: ties are
/// broken by symbol number. A tree deeper than `limit` is rebuilt with halved frequencies.
void build_lengths(const std::uint32_t* freq_in, int n, int limit, std::uint8_t* lengths) {
  std::vector<std::uint64_t> freq(freq_in, freq_in + n);
  int used = 0;
  for (int s = 0; s < n; ++s) used += freq[static_cast<std::size_t>(s)] != 0;
  for (int s = 0; used < 2 && s < n; ++s) {
    if (freq[static_cast<std::size_t>(s)] == 0) {
      freq[static_cast<std::size_t>(s)] = 1;
      ++used;
    }
  }
  std::fill(lengths, lengths + n, std::uint8_t{0});
  std::vector<int> leaves;
  std::vector<std::uint64_t> weight;
  std::vector<int> parent;
  for (;;) {
    leaves.clear();
    for (int s = 0; s < n; ++s) {
      if (freq[static_cast<std::size_t>(s)] != 0) leaves.push_back(s);
    }
    std::stable_sort(leaves.begin(), leaves.end(), [&](int a, int b) {
      return freq[static_cast<std::size_t>(a)] < freq[static_cast<std::size_t>(b)];
    });
    // Two queues: sorted leaves [0, m), internal nodes [m, 2m-1) made in increasing weight.
    const std::size_t m = leaves.size();
    weight.assign(2 * m - 1, 0);
    parent.assign(2 * m - 1, 0);
    for (std::size_t i = 0; i < m; ++i) weight[i] = freq[static_cast<std::size_t>(leaves[i])];
    std::size_t next_leaf = 0, next_inner = m;
    const auto take = [&](std::size_t made) {
      if (next_leaf < m && (next_inner >= made || weight[next_leaf] <= weight[next_inner])) return next_leaf++;
      return next_inner++;
    };
    for (std::size_t made = m; made < 2 * m - 1; ++made) {
      const std::size_t a = take(made), b = take(made);
      weight[made] = weight[a] + weight[b];
      parent[a] = parent[b] = static_cast<int>(made);
    }
    // Depths from the root down: a parent is always made after its children.
    std::vector<int> depth(2 * m - 1, 0);
    int deepest = 0;
    for (std::size_t k = 2 * m - 1; k-- > 0;) {
      if (k + 1 < 2 * m - 1) depth[k] = depth[static_cast<std::size_t>(parent[k])] + 1;
      if (k < m) deepest = std::max(deepest, depth[k]);
    }
    if (deepest <= limit) {
      for (std::size_t i = 0; i < m; ++i) lengths[leaves[i]] = static_cast<std::uint8_t>(depth[i]);
      return;
    }
    for (auto& f : freq) {
      if (f != 0) f = std::max<std::uint64_t>(1, f >> 1);
    }
  }
}

/// Canonical codes (RFC 1951 3.2.2), bit-reversed: deflate sends Huffman codes high bit first
/// into a stream that is filled from the low bit.
void canonical_codes(const std::uint8_t* lengths, int n, std::uint16_t* codes) {
  std::array<int, kMaxCodeBits + 2> count{}, next{};
  for (int s = 0; s < n; ++s) ++count[lengths[s]];
  count[0] = 0;
  int code = 0;
  for (int bits = 1; bits <= kMaxCodeBits; ++bits) {
    code = (code + count[static_cast<std::size_t>(bits) - 1]) << 1;
    next[static_cast<std::size_t>(bits)] = code;
  }
  for (int s = 0; s < n; ++s) {
    const int len = lengths[s];
    codes[s] = 0;
    if (len == 0) continue;
    int c = next[static_cast<std::size_t>(len)]++, r = 0;
    for (int i = 0; i < len; ++i, c >>= 1) r = (r << 1) | (c & 1);
    codes[s] = static_cast<std::uint16_t>(r);
  }
}

// ---- the bit stream --------------------------------------------------------------------------

class BitWriter {
 public:
  explicit BitWriter(std::uint8_t* out) : p_(out) {}
  /// `bits` holds `n` <= 32 bits, nothing above them.
  void put(std::uint32_t bits, unsigned n) {
    buf_ |= static_cast<std::uint64_t>(bits) << count_;
    count_ += n;
    if (count_ >= 32) {
      p_[0] = static_cast<std::uint8_t>(buf_);
      p_[1] = static_cast<std::uint8_t>(buf_ >> 8);
      p_[2] = static_cast<std::uint8_t>(buf_ >> 16);
      p_[3] = static_cast<std::uint8_t>(buf_ >> 24);
      p_ += 4;
      buf_ >>= 32;
      count_ -= 32;
    }
  }
  /// Pads to a whole byte; returns the end of the written bytes.
  std::uint8_t* finish() {
    while (count_ > 0) {
      *p_++ = static_cast<std::uint8_t>(buf_);
      buf_ >>= 8;
      count_ = count_ >= 8 ? count_ - 8 : 0;
    }
    return p_;
  }

 private:
  std::uint8_t* p_;
  std::uint64_t buf_ = 0;
  unsigned count_ = 0;
};

// ---- matching ------------------------------------------------------------------------------

std::uint64_t load64(const std::uint8_t* p) {
  std::uint64_t v;
  std::memcpy(&v, p, 8);
  return v;
}

/// How many bytes (up to `limit`) at `a` equal those at `b`.
std::size_t match_length(const std::uint8_t* a, const std::uint8_t* b, std::size_t limit) {
  std::size_t k = 0;
  for (; k + 8 <= limit; k += 8) {
    const std::uint64_t x = load64(a + k) ^ load64(b + k);
    if (x != 0) {
      if constexpr (std::endian::native == std::endian::little) return k + static_cast<std::size_t>(std::countr_zero(x)) / 8;
      break;  // big endian: the byte loop below finds it
    }
  }
  while (k < limit && a[k] == b[k]) ++k;
  return k;
}

std::uint32_t load32(const std::uint8_t* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

// A token: a literal byte (< 256), or a match: kMatchBit | distance << 9 | length (3..258).
constexpr std::uint32_t kMatchBit = 1u << 31;
constexpr int kHashBits = 14;

struct Scratch {
  std::vector<std::uint32_t> tokens;  // kept between frames (no per-frame page faults)
  std::vector<std::uint32_t> last;    // hash of 4 bytes -> the last position + 1 that had it
};

Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

void put_u32_be(std::uint8_t* p, std::uint32_t v) {
  p[0] = static_cast<std::uint8_t>(v >> 24);
  p[1] = static_cast<std::uint8_t>(v >> 16);
  p[2] = static_cast<std::uint8_t>(v >> 8);
  p[3] = static_cast<std::uint8_t>(v);
}

}  // namespace

std::size_t deflate_frame_rows(const std::uint8_t* data, std::size_t size, std::size_t row_bytes,
                               std::size_t pixel_bytes, std::vector<std::uint8_t>& out, std::size_t at) {
  // Pass 1: tokens and their frequencies. Greedy: the longer of the two candidate matches
  // (the pixel to the left when equal: its distance costs fewer bits); when neither is long, the
  // last place the next 4 bytes were seen (a table filled only where a literal or a match
  // starts: text glyphs and diagonal lines repeat at other distances); else a literal.
  Scratch& s = scratch();
  std::vector<std::uint32_t>& tokens = s.tokens;
  tokens.clear();  // capacity kept: a frame needs far fewer tokens than bytes, so grown as needed
  s.last.assign(std::size_t{1} << kHashBits, 0);  // cleared per frame: the output depends on this frame only
  std::uint32_t* last = s.last.data();
  std::array<std::uint32_t, kLitLenSymbols> ll_freq{};
  std::array<std::uint32_t, kDistSymbols> d_freq{};
  const bool up_ok = row_bytes >= 1 && row_bytes <= kMaxDistance;
  const bool left_ok = pixel_bytes >= 1 && pixel_bytes <= kMaxDistance;
  constexpr std::size_t kGoodEnough = 32;  // a match this long is taken without looking further
  std::uint64_t extra_bits = 0;  // length and distance extra bits of all matches
  for (std::size_t i = 0; i < size;) {
    const std::size_t limit = std::min<std::size_t>(kMaxMatch, size - i);
    std::size_t len = 0, dist = 0;
    if (left_ok && i >= pixel_bytes) {
      len = match_length(data + i, data + i - pixel_bytes, limit);
      dist = pixel_bytes;
    }
    if (up_ok && len < limit && i >= row_bytes) {
      const std::size_t l = match_length(data + i, data + i - row_bytes, limit);
      if (l > len) {
        len = l;
        dist = row_bytes;
      }
    }
    if (len < kGoodEnough && limit >= 4) {
      const std::uint32_t h = (load32(data + i) * 2654435761u) >> (32 - kHashBits);
      const std::size_t seen = last[h];
      last[h] = static_cast<std::uint32_t>(i + 1);
      if (seen != 0 && i - (seen - 1) <= kMaxDistance) {
        const std::size_t l = match_length(data + i, data + seen - 1, limit);
        if (l > len + 1) {  // a farther distance costs more bits: take it when clearly longer
          len = l;
          dist = i - (seen - 1);
        }
      }
    }
    if (len >= 3) {
      tokens.push_back(kMatchBit | static_cast<std::uint32_t>(dist << 9) | static_cast<std::uint32_t>(len));
      const std::size_t li = kLengths.index[len];
      ++ll_freq[257 + li];
      const int ds = kDistanceSymbol(dist);
      ++d_freq[static_cast<std::size_t>(ds)];
      extra_bits += kLenExtra[li] + kDistExtra[static_cast<std::size_t>(ds)];
      i += len;
    } else {
      tokens.push_back(data[i]);
      ++ll_freq[data[i]];
      ++i;
    }
  }
  ll_freq[kEndOfBlock] = 1;

  // The codes for this frame.
  std::array<std::uint8_t, kLitLenSymbols> ll_len{};
  std::array<std::uint8_t, kDistSymbols> d_len{};
  build_lengths(ll_freq.data(), kLitLenSymbols, kMaxCodeBits, ll_len.data());
  build_lengths(d_freq.data(), kDistSymbols, kMaxCodeBits, d_len.data());
  std::array<std::uint16_t, kLitLenSymbols> ll_code{};
  std::array<std::uint16_t, kDistSymbols> d_code{};
  canonical_codes(ll_len.data(), kLitLenSymbols, ll_code.data());
  canonical_codes(d_len.data(), kDistSymbols, d_code.data());

  // The code lengths themselves, run-length coded with symbols 0-18 (RFC 1951 3.2.7).
  int hlit = kLitLenSymbols;
  while (hlit > 257 && ll_len[static_cast<std::size_t>(hlit) - 1] == 0) --hlit;
  int hdist = kDistSymbols;
  while (hdist > 1 && d_len[static_cast<std::size_t>(hdist) - 1] == 0) --hdist;
  std::vector<std::uint8_t> all_lengths(ll_len.begin(), ll_len.begin() + hlit);
  all_lengths.insert(all_lengths.end(), d_len.begin(), d_len.begin() + hdist);
  struct ClToken {
    std::uint8_t symbol, extra;
  };
  std::vector<ClToken> cl_tokens;
  std::array<std::uint32_t, 19> cl_freq{};
  for (std::size_t i = 0; i < all_lengths.size();) {
    const std::uint8_t v = all_lengths[i];
    std::size_t run = 1;
    while (i + run < all_lengths.size() && all_lengths[i + run] == v) ++run;
    i += run;
    if (v == 0) {
      for (; run >= 11; ) {
        const std::size_t r = std::min<std::size_t>(run, 138);
        cl_tokens.push_back({18, static_cast<std::uint8_t>(r - 11)});
        run -= r;
      }
      if (run >= 3) {
        cl_tokens.push_back({17, static_cast<std::uint8_t>(run - 3)});
        run = 0;
      }
    } else {
      cl_tokens.push_back({v, 0});
      --run;
      for (; run >= 3; ) {
        const std::size_t r = std::min<std::size_t>(run, 6);
        cl_tokens.push_back({16, static_cast<std::uint8_t>(r - 3)});
        run -= r;
      }
    }
    for (; run > 0; --run) cl_tokens.push_back({v, 0});
  }
  for (const ClToken& t : cl_tokens) ++cl_freq[t.symbol];
  std::array<std::uint8_t, 19> cl_len{};
  std::array<std::uint16_t, 19> cl_code{};
  build_lengths(cl_freq.data(), 19, kMaxCodeLengthBits, cl_len.data());
  canonical_codes(cl_len.data(), 19, cl_code.data());
  int hclen = 19;
  while (hclen > 4 && cl_len[kCodeLengthOrder[static_cast<std::size_t>(hclen) - 1]] == 0) --hclen;

  // The exact size of the Huffman block, against stored blocks.
  static constexpr std::array<unsigned, 3> kClExtraBits = {2, 3, 7};  // symbols 16, 17, 18
  std::uint64_t bits = 3 + 5 + 5 + 4 + 3 * static_cast<std::uint64_t>(hclen);
  for (const ClToken& t : cl_tokens) bits += cl_len[t.symbol] + (t.symbol >= 16 ? kClExtraBits[t.symbol - 16u] : 0u);
  for (int sym = 0; sym < kLitLenSymbols; ++sym) bits += static_cast<std::uint64_t>(ll_freq[static_cast<std::size_t>(sym)]) * ll_len[static_cast<std::size_t>(sym)];
  for (int sym = 0; sym < kDistSymbols; ++sym) bits += static_cast<std::uint64_t>(d_freq[static_cast<std::size_t>(sym)]) * d_len[static_cast<std::size_t>(sym)];
  bits += extra_bits;
  const std::size_t huffman_bytes = static_cast<std::size_t>((bits + 7) / 8);
  constexpr std::size_t kStoredMax = 65535;
  const std::size_t stored_blocks = std::max<std::size_t>(1, (size + kStoredMax - 1) / kStoredMax);
  const std::size_t stored_bytes = size + 5 * stored_blocks;
  const bool stored = stored_bytes <= huffman_bytes;

  const std::size_t needed = 2 + std::min(huffman_bytes, stored_bytes) + 4;
  if (out.size() < at + needed) out.resize(at + needed);
  std::uint8_t* p = out.data() + at;
  p[0] = 0x78;  // deflate, 32 KiB window
  p[1] = 0x01;  // no dictionary, "fastest" (0x7801 is a multiple of 31)
  p += 2;
  if (stored) {
    for (std::size_t b = 0, pos = 0; b < stored_blocks; ++b) {
      const std::size_t len = std::min(kStoredMax, size - pos);
      *p++ = b + 1 == stored_blocks ? 1 : 0;  // BFINAL, BTYPE 00, padded to the byte
      p[0] = static_cast<std::uint8_t>(len);
      p[1] = static_cast<std::uint8_t>(len >> 8);
      p[2] = static_cast<std::uint8_t>(~len);
      p[3] = static_cast<std::uint8_t>(~len >> 8);
      p += 4;
      if (len > 0) std::memcpy(p, data + pos, len);
      p += len;
      pos += len;
    }
  } else {
    BitWriter w(p);
    w.put(1 | (2u << 1), 3);  // BFINAL, BTYPE 10 (dynamic Huffman codes)
    w.put(static_cast<std::uint32_t>(hlit - 257), 5);
    w.put(static_cast<std::uint32_t>(hdist - 1), 5);
    w.put(static_cast<std::uint32_t>(hclen - 4), 4);
    for (int k = 0; k < hclen; ++k) w.put(cl_len[kCodeLengthOrder[static_cast<std::size_t>(k)]], 3);
    for (const ClToken& t : cl_tokens) {
      w.put(cl_code[t.symbol], cl_len[t.symbol]);
      if (t.symbol >= 16) w.put(t.extra, kClExtraBits[t.symbol - 16u]);
    }
    // Pass 2: the tokens.
    for (const std::uint32_t tok : tokens) {
      if ((tok & kMatchBit) == 0) {
        w.put(ll_code[tok], ll_len[tok]);
        continue;
      }
      const std::uint32_t len = tok & 0x1ffu;
      const std::size_t li = kLengths.index[len];
      const std::size_t sym = 257 + li;
      w.put(ll_code[sym] | ((len - kLenBase[li]) << ll_len[sym]), ll_len[sym] + kLenExtra[li]);
      const std::uint32_t dist = (tok >> 9) & 0xffffu;
      const auto ds = static_cast<std::size_t>(kDistanceSymbol(dist));
      w.put(d_code[ds] | ((dist - kDistBase[ds]) << d_len[ds]), d_len[ds] + kDistExtra[ds]);
    }
    w.put(ll_code[kEndOfBlock], ll_len[kEndOfBlock]);
    p = w.finish();
  }
  put_u32_be(p, static_cast<std::uint32_t>(libdeflate_adler32(1, data, size)));
  p += 4;
  return static_cast<std::size_t>(p - (out.data() + at));
}

}  // namespace dmiasim::image
