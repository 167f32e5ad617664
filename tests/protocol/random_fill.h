/// @file
/// Test helpers that walk the schema's visit() functions: a visitor that fills any visitable
/// struct with random (often extreme) values within its bounds, and one that records where each
/// field lands in the encoding.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "protocol/codec.h"
#include "protocol/wire.h"

namespace vireo::protocol::testing {

/// Fills fields with random values. Integers and floats are drawn half of the time from their
/// extremes (0, ±1, min, max, lowest, denormals, ±inf, -0, and NaN when allowed); strings, byte
/// strings and lists get a random length up to their bound (often exactly 0 or the bound); enums a
/// random known value. With `max_sizes`, every string and list is filled to its bound.
class RandomFiller {
 public:
  explicit RandomFiller(std::mt19937_64& rng, bool allow_nan = true, bool max_sizes = false)
      : rng_(rng), allow_nan_(allow_nan), max_sizes_(max_sizes) {}

  /// True when some float got a NaN (operator== is then false by definition).
  bool made_nan() const { return made_nan_; }

  template <class T>
  void operator()(const char*, T&& field, const char*, const char*) {
    fill(field);
  }

  template <class T>
  requires std::is_integral_v<T>
  void fill(T& v) {
    using L = std::numeric_limits<T>;
    switch (pick(8)) {
      case 0:
        v = 0;
        break;
      case 1:
        v = L::max();
        break;
      case 2:
        v = L::min();
        break;
      case 3:
        v = static_cast<T>(1);
        break;
      case 4:
        v = static_cast<T>(L::max() - 1);
        break;
      default:
        v = static_cast<T>(rng_());
        break;
    }
  }
  template <class T>
  requires std::is_floating_point_v<T>
  void fill(T& v) {
    using L = std::numeric_limits<T>;
    switch (pick(24)) {
      case 0:
        v = 0;
        break;
      case 1:
        v = -T(0);
        break;
      case 2:
        v = L::max();
        break;
      case 3:
        v = L::lowest();
        break;
      case 4:
        v = L::min();
        break;
      case 5:
        v = L::denorm_min();
        break;
      case 6:
        v = L::infinity();
        break;
      case 7:
        v = -L::infinity();
        break;
      case 8:
        v = L::epsilon();
        break;
      case 9:
        if (allow_nan_) {
          v = L::quiet_NaN();
          made_nan_ = true;
        } else {
          v = 1;
        }
        break;
      case 10:
      case 11: {
        // Any bit pattern (NaN payloads included when allowed).
        std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t> bits =
            static_cast<decltype(bits)>(rng_());
        std::memcpy(&v, &bits, sizeof v);
        if (std::isnan(v)) {
          if (allow_nan_) {
            made_nan_ = true;
          } else {
            v = 2;
          }
        }
        break;
      }
      default:
        v = std::uniform_real_distribution<T>(-1e6, 1e6)(rng_);
        break;
    }
  }
  template <class E>
  requires std::is_enum_v<E>
  void fill(E& v) {
    do {
      v = static_cast<E>(pick(8));
    } while (!is_known(v));
  }
  void fill(Bounded<std::string> s) {
    s.value.resize(length(s.bound));
    for (char& c : s.value) c = static_cast<char>(rng_());
  }
  void fill(Bounded<std::vector<std::uint8_t>> b) {
    b.value.resize(length(b.bound));
    for (auto& c : b.value) c = static_cast<std::uint8_t>(rng_());
  }
  template <Visitable T>
  void fill(Bounded<std::vector<T>> list) {
    list.value.clear();
    list.value.resize(length(list.bound));
    for (T& item : list.value) fill(item);
  }
  template <Visitable T>
  void fill(T& nested) {
    nested.visit(*this);
  }

 private:
  std::size_t pick(std::size_t n) {
    return std::uniform_int_distribution<std::size_t>(0, n - 1)(rng_);
  }
  std::size_t length(std::size_t bound) {
    if (max_sizes_) return bound;
    switch (pick(6)) {
      case 0:
        return 0;
      case 1:
        return bound;
      default:
        return std::uniform_int_distribution<std::size_t>(0, bound)(rng_);
    }
  }

  std::mt19937_64& rng_;
  bool allow_nan_;
  bool max_sizes_;
  bool made_nan_ = false;
};

template <class T>
T random_value(std::mt19937_64& rng, bool allow_nan = true, bool* made_nan = nullptr) {
  T value{};
  RandomFiller f(rng, allow_nan);
  f.fill(value);
  if (made_nan) *made_nan = f.made_nan();
  return value;
}

/// Where one field of an encoded value lies.
struct FieldSpan {
  enum class Kind { scalar, enumeration, length_prefix } kind;
  std::string name;
  std::size_t offset;
  std::size_t size;
  std::size_t bound = 0;                    ///< for length prefixes
  std::function<bool(std::uint8_t)> valid;  ///< for enumerations: is the raw value known
};

/// Walks a value as the Writer would and records the offset of every scalar, enum and length
/// prefix. `end` is the encoded size.
class LayoutRecorder {
 public:
  std::vector<FieldSpan> fields;
  std::size_t end = 0;

  template <class T>
  void operator()(const char* name, T&& field, const char*, const char*) {
    walk(name, field);
  }

  template <Scalar T>
  void walk(const char* name, T&) {
    fields.push_back({FieldSpan::Kind::scalar, name, end, sizeof(T), 0, {}});
    end += sizeof(T);
  }
  template <class E>
  requires std::is_enum_v<E>
  void walk(const char* name, E&) {
    static_assert(sizeof(E) == 1);
    fields.push_back({FieldSpan::Kind::enumeration, name, end, 1, 0,
                      [](std::uint8_t raw) { return is_known(static_cast<E>(raw)); }});
    end += 1;
  }
  void walk(const char* name, Bounded<std::string> s) { bytes(name, s.value.size(), s.bound); }
  void walk(const char* name, Bounded<std::vector<std::uint8_t>> b) {
    bytes(name, b.value.size(), b.bound);
  }
  template <Visitable T>
  void walk(const char* name, Bounded<std::vector<T>> list) {
    fields.push_back({FieldSpan::Kind::length_prefix, name, end, 2, list.bound, {}});
    end += 2;
    for (T& item : list.value) walk(name, item);
  }
  template <Visitable T>
  void walk(const char*, T& nested) {
    nested.visit(*this);
  }

 private:
  void bytes(const char* name, std::size_t n, std::size_t bound) {
    fields.push_back({FieldSpan::Kind::length_prefix, name, end, 2, bound, {}});
    end += 2 + n;
  }
};

template <class T>
LayoutRecorder layout_of(T value) {
  LayoutRecorder r;
  r.walk("", value);
  return r;
}

/// The message types of the schema, as a list for typed tests and loops.
template <class... T>
struct TypeList {};
using AllMessages = TypeList<Heartbeat, AgentHealth, Command, CommandAck, Chunk>;

}  // namespace vireo::protocol::testing
