#include "hil/rt/heap_reserve.hpp"

#include <malloc.h>
#include <unistd.h>

#include <cstdlib>

namespace hil::rt {

std::string reserve_heap(std::size_t bytes) {
  // Every thread on the main arena: one pool to pre-touch, one high-water mark.
  const bool arena = mallopt(M_ARENA_MAX, 1) == 1;
  // Large blocks (Cyclone's receive buffers) from the heap, freed memory kept for reuse.
  const bool no_mmap = mallopt(M_MMAP_MAX, 0) == 1;
  const bool no_trim = mallopt(M_TRIM_THRESHOLD, -1) == 1;
  // Grow the heap by what is needed, not by glibc's 128 KiB padding: should live memory outgrow
  // the reserve, RSS (mlocked in the rig) then rises by the real amount, not in 132 KiB steps.
  const bool no_pad = mallopt(M_TOP_PAD, 0) == 1;
  if (!arena || !no_mmap || !no_trim || !no_pad) {
    return "heap reserve: malloc tuning NOT available (sanitizer build?); RSS may creep up";
  }
  void* block = std::malloc(bytes);
  if (block == nullptr) return "heap reserve: could not allocate " + std::to_string(bytes) + " B";
  // A write to every page. Not memset(0): GCC turns malloc + memset(0) into calloc, and calloc
  // skips clearing memory fresh from the kernel, so nothing would be touched.
  const long page = sysconf(_SC_PAGESIZE);
  const std::size_t step = page > 0 ? static_cast<std::size_t>(page) : 4096;
  volatile unsigned char* bytes_ptr = static_cast<unsigned char*>(block);
  for (std::size_t i = 0; i < bytes; i += step) bytes_ptr[i] = 0x5a;
  std::free(block);
  return "heap reserve: " + std::to_string(bytes / 1024) +
         " KiB touched and kept (one arena, no mmap, no trim, no top pad)";
}

HeapFigures heap_figures() {
  const struct mallinfo2 m = mallinfo2();
  HeapFigures f;
  f.heap_bytes = m.arena;
  f.mmap_bytes = m.hblkhd;
  f.in_use_bytes = m.uordblks + m.hblkhd;
  return f;
}

}  // namespace hil::rt
