/// @file large_array_allocator.hpp
/// An allocator for large arrays of trivial values (the BF table's 1.5 GB of indices): a vector
/// resized with it leaves its new elements uninitialised (no zero fill before the array is
/// written anyway) and, on Linux, asks for huge pages for blocks of 2 MiB and more (fewer page
/// faults and TLB misses while the array is filled out of order).
#pragma once

#include <cstddef>
#include <new>
#include <type_traits>
#include <utility>

namespace continuum::detail {

/// @p bytes of memory (2 MiB aligned, huge pages advised, when @p bytes >= 2 MiB); throws
/// std::bad_alloc. Free with freeLargeArray.
void* allocateLargeArray(std::size_t bytes);
/// Frees memory of allocateLargeArray.
void freeLargeArray(void* memory) noexcept;

/// std::allocator-like; default construction leaves a T uninitialised.
template <class T>
struct LargeArrayAllocator {
  static_assert(std::is_trivial_v<T>, "for arrays of trivial values only");
  using value_type = T;

  LargeArrayAllocator() = default;
  template <class U>
  LargeArrayAllocator(const LargeArrayAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) { return static_cast<T*>(allocateLargeArray(n * sizeof(T))); }
  void deallocate(T* p, std::size_t) noexcept { freeLargeArray(p); }

  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;  // default-initialised: no zero fill
  }
  template <class U, class... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }

  template <class U>
  bool operator==(const LargeArrayAllocator<U>&) const noexcept {
    return true;
  }
  template <class U>
  bool operator!=(const LargeArrayAllocator<U>&) const noexcept {
    return false;
  }
};

}  // namespace continuum::detail
