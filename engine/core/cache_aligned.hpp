#pragma once
// An allocator whose blocks start on a cache line (64 bytes), for the arrays the step streams
// through: with the default 16-byte alignment most 64-byte vector loads of a loop span two lines
// (measured on the kick-drift loop alone: 1.56 against 1.18 us at 1000 grains, AVX-512).
#include <cstddef>
#include <new>
#include <vector>

namespace vibrochute {

template <class T>
struct CacheAligned {
  using value_type = T;
  static constexpr std::align_val_t kAlign{64};
  CacheAligned() = default;
  template <class U>
  constexpr CacheAligned(const CacheAligned<U>&) noexcept {}
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), kAlign)); }
  void deallocate(T* p, std::size_t n) noexcept { ::operator delete(p, n * sizeof(T), kAlign); }
  friend bool operator==(const CacheAligned&, const CacheAligned&) { return true; }
};

// A column of per-grain (or per-contact) doubles.
using Column = std::vector<double, CacheAligned<double>>;

}  // namespace vibrochute
