// SPDX-License-Identifier: MIT
#pragma once
/// @file
/// A minimal binary codec for exact state: fixed-width integers and doubles copied bit for bit
/// (so infinities, signed zeros and every rounding survive a round trip, which decimal JSON
/// does not guarantee for non-finite values). Used by the gain-region checkpoints and the MPI
/// exchange of decisions. The byte order is the machine's: a checkpoint is read back on the
/// machine (or cluster of one architecture) that wrote it.

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <type_traits>

#include "quadcert/core/error.h"

namespace qc {

/// FNV-1a, 64 bits (Fowler, Noll, Vo; the published definition:
/// http://www.isthe.com/chongo/tech/comp/fnv/ and draft-eastlake-fnv, "The FNV Non-Cryptographic
/// Hash Algorithm"): start at the offset basis; for each byte, XOR it into the low byte, then
/// multiply by the FNV prime modulo 2^64. Each step is a bijection of the 64-bit state (the
/// prime is odd), so changing any one byte always changes the result; a truncated or extended
/// input changes it except by chance (2^-64). Not a cryptographic hash: it detects damage, not
/// tampering.
inline std::uint64_t fnv1a_64(std::string_view bytes) {
  constexpr std::uint64_t kOffsetBasis = 14695981039346656037ull;  // FNV-1a 64 offset basis
  constexpr std::uint64_t kPrime = 1099511628211ull;               // 2^40 + 2^8 + 0xb3
  std::uint64_t h = kOffsetBasis;
  for (const char ch : bytes) {
    h ^= static_cast<std::uint8_t>(ch);
    h *= kPrime;
  }
  return h;
}

/// Appends values to a byte string.
class ByteWriter {
 public:
  template <class T>
  void put(T value) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto at = bytes_.size();
    bytes_.resize(at + sizeof(T));
    std::memcpy(bytes_.data() + at, &value, sizeof(T));
  }
  void put_string(const std::string& s) {
    put<std::uint64_t>(s.size());
    bytes_ += s;
  }
  const std::string& bytes() const { return bytes_; }
  std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

/// Reads values written by ByteWriter, in the same order. Throws InvalidInput naming `what`
/// when the bytes end early (a damaged file).
class ByteReader {
 public:
  ByteReader(const std::string& bytes, std::string what) : bytes_(bytes), what_(std::move(what)) {}
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T));
    T value;
    std::memcpy(&value, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }
  std::string get_string() {
    const auto n = get<std::uint64_t>();
    need(n);
    std::string s = bytes_.substr(pos_, std::size_t(n));
    pos_ += std::size_t(n);
    return s;
  }
  /// A count that must fit in the bytes left at `min_bytes_each` bytes per element.
  std::size_t get_count(std::size_t min_bytes_each) {
    const auto n = get<std::uint64_t>();
    if (min_bytes_each > 0 && n > (bytes_.size() - pos_) / min_bytes_each) fail();
    return std::size_t(n);
  }
  bool at_end() const { return pos_ == bytes_.size(); }
  [[noreturn]] void fail() const {
    throw InvalidInput(what_ + " is damaged (ends early or holds an impossible value at byte " +
                       std::to_string(pos_) + ")");
  }

 private:
  void need(std::uint64_t n) const {
    if (n > bytes_.size() - pos_) fail();
  }
  const std::string& bytes_;
  std::string what_;
  std::size_t pos_ = 0;
};

}  // namespace qc
