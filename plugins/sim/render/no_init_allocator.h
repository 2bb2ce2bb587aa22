// vgrasp::sim::NoInitAllocator — the renderer's buffers (ray tables, per-thread
// scratch) without zero-filling, in transparent huge pages when large.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <type_traits>
#include <utility>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace vgrasp::sim {

// std::allocator that leaves elements uninitialised (no memset, and pages a
// lazy ray table never needs are never touched). Blocks of 2 MB and more are
// 2 MB aligned and marked for transparent huge pages where the kernel offers
// them (madvise mode): a ray table's first touch then costs a few faults, not
// one per 4 KB page (page faults are expensive on virtual machines).
template <typename T>
struct NoInitAllocator : std::allocator<T> {
  static constexpr size_t kHuge = size_t(1) << 21;
  template <typename U>
  struct rebind {
    using other = NoInitAllocator<U>;
  };
  NoInitAllocator() = default;
  template <typename U>
  NoInitAllocator(const NoInitAllocator<U>&) {}
  T* allocate(size_t n) {
    const size_t bytes = n * sizeof(T);
    if (bytes < kHuge) return std::allocator<T>::allocate(n);
    void* p = std::aligned_alloc(kHuge, (bytes + kHuge - 1) / kHuge * kHuge);
    if (!p) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(p, (bytes + kHuge - 1) / kHuge * kHuge, MADV_HUGEPAGE);  // a hint; failure is harmless
#endif
    return static_cast<T*>(p);
  }
  void deallocate(T* p, size_t n) {
    if (n * sizeof(T) < kHuge) std::allocator<T>::deallocate(p, n);
    else std::free(p);
  }
  template <typename U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible<U>::value) {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... A>
  void construct(U* p, A&&... a) {
    ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
  }
};
using RayVector = std::vector<float, NoInitAllocator<float>>;

}  // namespace vgrasp::sim
