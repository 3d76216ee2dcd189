// SPDX-License-Identifier: MIT
// Binary streams of the checkpoints (the DEM's, the samplers', the thermal network's of a feed run with
// heat). Values are written as their raw bytes in the machine's byte order (doubles bit-exact); a byte-order
// mark after the magic rejects a checkpoint of the other order. Every byte from the magic on enters a running
// FNV-1a 64 hash, written after the last section and checked by the reader, so a corrupted checkpoint is
// rejected. The reader checks every read against the end of the data, reads vectors in chunks (a corrupted
// count cannot allocate more than the file holds), checks bools and enums for their valid values, and names
// the field and byte offset in its errors.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <istream>
#include <ostream>
#include <string>
#include <type_traits>
#include <vector>

#include "granutherm/common/checkpoint_error.hpp"

namespace gt::ckpt {

inline constexpr uint32_t kByteOrderMark = 0x01020304u;
inline constexpr uint64_t kFnvOffset = 0xcbf29ce484222325ULL;
inline constexpr uint64_t kFnvPrime = 0x100000001b3ULL;

inline uint64_t fnv1a(uint64_t h, const void* data, size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t k = 0; k < n; ++k) h = (h ^ p[k]) * kFnvPrime;
  return h;
}

/// Shortest round-trip text of a double, for messages.
inline std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

class Writer {
 public:
  /// Writes the magic (8 characters), the format version and the byte-order mark.
  Writer(std::ostream& out, const char (&magic)[9], uint32_t version) : o_(out) {
    bytes(magic, 8);
    pod(version);
    pod(kByteOrderMark);
  }
  void bytes(const void* p, size_t n) {
    h_ = fnv1a(h_, p, n);
    o_.write(static_cast<const char*>(p), static_cast<std::streamsize>(n));
  }
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes(&v, sizeof v);
  }
  void boolean(bool b) { pod(static_cast<uint8_t>(b ? 1 : 0)); }
  void count(size_t n) { pod(static_cast<uint64_t>(n)); }
  void str(const std::string& s) {
    count(s.size());
    bytes(s.data(), s.size());
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    count(v.size());
    bytes(v.data(), v.size() * sizeof(T));
  }
  /// Section tag (4 characters).
  void tag(const char (&t)[5]) { bytes(t, 4); }
  /// Writes the hash and checks the stream.
  void finish(const char* what) {
    const uint64_t h = h_;
    o_.write(reinterpret_cast<const char*>(&h), sizeof h);
    o_.flush();
    if (!o_) throw CheckpointError(std::string(what) + ": writing the checkpoint failed (stream error)");
  }

 private:
  std::ostream& o_;
  uint64_t h_ = kFnvOffset;
};

class Reader {
 public:
  /// Reads and checks the magic, the format version and the byte-order mark. `what` starts every message.
  Reader(std::istream& in, const char (&magic)[9], uint32_t version, std::string what)
      : Reader(in, magic, version, version, std::move(what)) {}
  /// As above, reading any format version from `oldest` to `version` (version() says which).
  Reader(std::istream& in, const char (&magic)[9], uint32_t oldest, uint32_t version, std::string what)
      : i_(in), what_(std::move(what)) {
    char m[8];
    bytes(m, 8, "magic");
    if (std::memcmp(m, magic, 8) != 0) {
      std::string got;
      for (char c : m) got += (c >= 32 && c < 127) ? c : '?';
      fail("not a " + std::string(magic, 8) + " checkpoint (the file starts with \"" + got + "\")");
    }
    const auto v = pod<uint32_t>("format version");
    const auto bom = pod<uint32_t>("byte-order mark");
    if (bom != kByteOrderMark) {
      fail(bom == 0x04030201u ? "written on a machine of the other byte order"
                              : "corrupted header (byte-order mark)");
    }
    if (v < oldest || v > version)
      fail("format version " + std::to_string(v) + ", this build reads version " +
           (oldest == version ? std::to_string(version)
                              : std::to_string(oldest) + " to " + std::to_string(version)) +
           " (written by an incompatible build)");
    version_ = v;
  }
  uint32_t version() const { return version_; }
  [[noreturn]] void fail(const std::string& msg) const { throw CheckpointError(what_ + ": " + msg); }
  void bytes(void* p, size_t n, const char* field) {
    i_.read(static_cast<char*>(p), static_cast<std::streamsize>(n));
    if (static_cast<size_t>(i_.gcount()) != n)
      fail("truncated: the data ends at byte " + std::to_string(pos_ + static_cast<size_t>(i_.gcount())) +
           " while reading " + field);
    h_ = fnv1a(h_, p, n);
    pos_ += n;
  }
  template <class T>
  T pod(const char* field) {
    static_assert(std::is_trivially_copyable_v<T>);
    T v;
    bytes(&v, sizeof v, field);
    return v;
  }
  bool boolean(const char* field) {
    const auto b = pod<uint8_t>(field);
    if (b > 1) fail(std::string("corrupted data: ") + field + " is not a bool");
    return b != 0;
  }
  /// An enum stored as int32 with values 0 .. n-1.
  template <class E>
  E enumeration(int n, const char* field) {
    const auto v = pod<int32_t>(field);
    if (v < 0 || v >= n) fail(std::string("corrupted data: ") + field + " = " + std::to_string(v));
    return static_cast<E>(v);
  }
  uint64_t count(const char* field) { return pod<uint64_t>(field); }
  std::string str(const char* field) {
    const uint64_t n = count(field);
    if (n > (1u << 20)) fail(std::string("corrupted data: length of ") + field);
    std::string s(n, '\0');
    bytes(s.data(), n, field);
    return s;
  }
  template <class T>
  void vec(std::vector<T>& v, const char* field) {
    static_assert(std::is_trivially_copyable_v<T>);
    const uint64_t n = count(field);
    v.clear();
    constexpr uint64_t chunk = (uint64_t{1} << 20) / sizeof(T) + 1;  // ~1 MiB per read
    for (uint64_t done = 0; done < n;) {
      const uint64_t k = std::min(chunk, n - done);
      v.resize(static_cast<size_t>(done + k));
      bytes(v.data() + done, static_cast<size_t>(k) * sizeof(T), field);
      done += k;
    }
  }
  /// A vector whose length must be `expected` (or 0 where allow_empty).
  template <class T>
  void vec(std::vector<T>& v, const char* field, size_t expected, bool allow_empty = false) {
    vec(v, field);
    if (v.size() != expected && !(allow_empty && v.empty()))
      fail(std::string("corrupted data: ") + field + " has " + std::to_string(v.size()) +
           " entries, expected " + std::to_string(expected));
  }
  void tag(const char (&t)[5]) {
    char got[4];
    bytes(got, 4, t);
    if (std::memcmp(got, t, 4) != 0)
      fail("corrupted data: section \"" + std::string(t, 4) + "\" expected at byte " +
           std::to_string(pos_ - 4));
  }
  /// Reads the stored hash and compares it with the hash of everything read.
  void finish() {
    const uint64_t h = h_;
    uint64_t stored;
    i_.read(reinterpret_cast<char*>(&stored), sizeof stored);
    if (i_.gcount() != sizeof stored)
      fail("truncated: the checksum at byte " + std::to_string(pos_) + " is missing");
    if (stored != h) fail("corrupted data: checksum mismatch");
  }
  size_t position() const { return pos_; }

 private:
  std::istream& i_;
  std::string what_;
  uint64_t h_ = kFnvOffset;
  size_t pos_ = 0;
  uint32_t version_ = 0;
};

}  // namespace gt::ckpt
