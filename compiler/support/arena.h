// A bump allocator for objects and arrays of a trivially copyable type (terms,
// bindings, condition nodes, arrays of pointers).
//
// The reduction builds O(pairs x depth) small objects that live as long as the
// compilation. One heap block each (a std::vector, a deque's 512-byte block)
// costs a malloc and a free apiece, and a malloc header on arrays of a few
// pointers. Here an allocation is O(1), a pointer bump; everything is freed at
// once with the arena, nothing one by one (bench/results/history.md).
//
// Blocks double from 64 KiB to 8 MiB, so a small program costs little memory and
// a large one few blocks. Blocks of 2 MiB and more are aligned to 2 MiB and
// marked for transparent huge pages: the first touch of fresh memory costs a
// page fault per 4 KiB page, a large share of a large run; a huge page takes
// one fault per 2 MiB.
#pragma once

#include <sys/mman.h>

#include <algorithm>
#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <type_traits>
#include <vector>

namespace gapps {

template <class T>
class ArrayArena {
  static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>,
                "ArrayArena holds plain data only: nothing is destroyed one by one");

public:
  ArrayArena() = default;
  ArrayArena(const ArrayArena&) = delete;
  ArrayArena& operator=(const ArrayArena&) = delete;
  ~ArrayArena() {
    for (void* b : blocks_) std::free(b);
  }

  // Room for n elements, not yet constructed (nullptr for n == 0): write each
  // with placement new or std::uninitialized_* before reading it.
  T* alloc(size_t n) {
    if (n == 0) return nullptr;
    if (left_ < n) newBlock(n);
    T* p = cur_;
    cur_ += n;
    left_ -= n;
    return p;
  }
  // One object, a copy of v.
  T* make(const T& v) { return new (alloc(1)) T(v); }
  // An array, a copy of [first, first + n).
  T* copy(const T* first, size_t n) {
    T* p = alloc(n);
    if (n) std::uninitialized_copy(first, first + n, p);
    return p;
  }

private:
  static constexpr size_t kMinBlock = size_t{64} << 10;
  static constexpr size_t kMaxBlock = size_t{8} << 20;
  static constexpr size_t kHuge = size_t{2} << 20;

  // The rest of the current block is left unused: at most one array's worth.
  void newBlock(size_t n) {
    size_t bytes = std::max(nextBytes_, n * sizeof(T));
    nextBytes_ = std::min(nextBytes_ * 2, kMaxBlock);
    void* b = nullptr;
    if (bytes >= kHuge) {
      bytes = (bytes + kHuge - 1) / kHuge * kHuge;
      b = std::aligned_alloc(kHuge, bytes);
      if (b) madvise(b, bytes, MADV_HUGEPAGE);  // advice only: without it, 4 KiB pages
    } else {
      b = std::aligned_alloc(alignof(T) > alignof(std::max_align_t) ? alignof(T) : alignof(std::max_align_t),
                             (bytes + alignof(std::max_align_t) - 1) / alignof(std::max_align_t) *
                                 alignof(std::max_align_t));
    }
    if (!b) throw std::bad_alloc();
    blocks_.push_back(b);
    cur_ = static_cast<T*>(b);
    left_ = bytes / sizeof(T);
  }

  std::vector<void*> blocks_;
  T* cur_ = nullptr;
  size_t left_ = 0;
  size_t nextBytes_ = kMinBlock;
};

}  // namespace gapps
