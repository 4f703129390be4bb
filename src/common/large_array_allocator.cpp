#include "continuum/common/large_array_allocator.hpp"

#include <cstdlib>

#include <sys/mman.h>

namespace continuum::detail {

void* allocateLargeArray(std::size_t bytes) {
  constexpr std::size_t kHugePage = std::size_t{2} << 20;
  void* memory = nullptr;
  if (bytes >= kHugePage) {
    const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    memory = std::aligned_alloc(kHugePage, rounded);
#ifdef MADV_HUGEPAGE
    if (memory != nullptr) madvise(memory, rounded, MADV_HUGEPAGE);  // a hint: may be ignored
#endif
  } else {
    memory = std::malloc(bytes == 0 ? 1 : bytes);
  }
  if (memory == nullptr) throw std::bad_alloc();
  return memory;
}

void freeLargeArray(void* memory) noexcept { std::free(memory); }

}  // namespace continuum::detail
