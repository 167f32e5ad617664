/// @file
/// Little-endian field codec with bounds checks. The Writer appends; the Reader never reads past
/// its span and turns every overrun, bad enum or oversized length into a failed state.
#pragma once

#include <algorithm>
#include <bit>
#include <concepts>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <type_traits>
#include <vector>

#include "protocol/schema.h"

namespace vireo::protocol {

static_assert(std::endian::native == std::endian::little, "the codec assumes a little-endian host");

template <class T>
concept Visitable = requires(T& t, int& v) {
  t.visit(v);
};

template <class T>
concept Scalar = std::is_arithmetic_v<T> && !std::is_same_v<T, bool>;

class Writer {
 public:
  explicit Writer(std::vector<std::uint8_t>& out) : out_(out) {}

  template <class T>
  void operator()(const char*, const T& value, const char*, const char*) {
    put(value);
  }

  template <Scalar T>
  void put(T value) {
    const auto old = out_.size();
    out_.resize(old + sizeof(T));
    std::memcpy(out_.data() + old, &value, sizeof(T));
  }
  template <class E>
  requires std::is_enum_v<E>
  void put(E value) { put(static_cast<std::underlying_type_t<E>>(value)); }
  // Values past their bound are cut at it so the output always decodes; callers keep within bounds.
  void put(const Bounded<std::string>& s) {
    put_bytes(s.value.data(), std::min(s.value.size(), s.bound));
  }
  void put(const Bounded<std::vector<std::uint8_t>>& b) {
    put_bytes(b.value.data(), std::min(b.value.size(), b.bound));
  }
  template <Visitable T>
  void put(const Bounded<std::vector<T>>& list) {
    const std::size_t n = std::min(list.value.size(), list.bound);
    put(static_cast<std::uint16_t>(n));
    for (std::size_t i = 0; i < n; ++i) put(list.value[i]);
  }
  template <Visitable T>
  void put(const T& nested) {
    // The visitor only reads; visit() is shared with the decoder, hence non-const.
    const_cast<T&>(nested).visit(*this);
  }

 private:
  void put_bytes(const void* data, std::size_t n) {
    put(static_cast<std::uint16_t>(n));
    const auto old = out_.size();
    out_.resize(old + n);
    if (n) std::memcpy(out_.data() + old, data, n);
  }
  std::vector<std::uint8_t>& out_;
};

class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> in) : in_(in) {}

  /// False once anything was out of bounds or invalid; later reads are no-ops.
  bool ok() const { return ok_; }
  bool at_end() const { return pos_ == in_.size(); }
  /// Bytes consumed so far.
  std::size_t position() const { return pos_; }
  const char* failed_field() const { return failed_field_; }

  template <class T>
  void operator()(const char* name, T&& target, const char*, const char*) {
    if (!ok_) return;
    get(target);
    if (!ok_ && !failed_field_) failed_field_ = name;
  }

  template <Scalar T>
  void get(T& value) {
    if (!take(sizeof(T))) return;
    std::memcpy(&value, in_.data() + pos_ - sizeof(T), sizeof(T));
  }
  template <class E>
  requires std::is_enum_v<E>
  void get(E& value) {
    std::underlying_type_t<E> raw{};
    get(raw);
    value = static_cast<E>(raw);
    if (ok_ && !is_known(value)) ok_ = false;
  }
  void get(Bounded<std::string> s) { get_bytes(s.value, s.bound); }
  void get(Bounded<std::vector<std::uint8_t>> b) { get_bytes(b.value, b.bound); }
  template <Visitable T>
  void get(Bounded<std::vector<T>> list) {
    std::uint16_t n = 0;
    get(n);
    if (!ok_ || n > list.bound) {
      ok_ = false;
      return;
    }
    list.value.clear();
    list.value.resize(n);
    for (T& item : list.value) get(item);
  }
  template <Visitable T>
  void get(T& nested) {
    nested.visit(*this);
  }

 private:
  bool take(std::size_t n) {
    if (!ok_ || in_.size() - pos_ < n) {
      ok_ = false;
      return false;
    }
    pos_ += n;
    return true;
  }
  template <class C>
  void get_bytes(C& out, std::size_t bound) {
    std::uint16_t n = 0;
    get(n);
    if (!ok_ || n > bound || !take(n)) {
      ok_ = false;
      return;
    }
    const auto* p = in_.data() + pos_ - n;
    out.assign(reinterpret_cast<const typename C::value_type*>(p),
               reinterpret_cast<const typename C::value_type*>(p + n));
  }

  std::span<const std::uint8_t> in_;
  std::size_t pos_ = 0;
  bool ok_ = true;
  const char* failed_field_ = nullptr;
};

}  // namespace vireo::protocol
