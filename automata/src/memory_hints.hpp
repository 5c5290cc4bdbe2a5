#pragma once
/// \file
/// Private to automata/: a memory hint shared by the large-graph code (Tarjan, the product).

#include <cstddef>
#include <cstdint>
#include <vector>

#include <unistd.h>
#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace tlmp::automata::detail {

/// Asks the kernel for transparent huge pages on a large array about to be filled: first-touch
/// page faults drop 512-fold (about a third of the build time of a 16M-state product, a sixth
/// of Tarjan's time on 16M vertices). A hint only (no effect off Linux or when THP is
/// disabled); untouched capacity stays unbacked either way.
template <class T>
void advise_huge_pages(const std::vector<T>& v) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  constexpr std::size_t kWorthIt = std::size_t{8} << 20;
  const std::size_t bytes = v.capacity() * sizeof(T);
  const long page = ::sysconf(_SC_PAGESIZE);
  if (bytes < kWorthIt || page <= 0) return;
  const auto page_size = static_cast<std::uintptr_t>(page);
  const auto end = reinterpret_cast<std::uintptr_t>(v.data()) + bytes;
  const auto begin = (reinterpret_cast<std::uintptr_t>(v.data()) + page_size - 1) / page_size *
                     page_size;
  if (end > begin) ::madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#else
  (void)v;
#endif
}

}  // namespace tlmp::automata::detail
