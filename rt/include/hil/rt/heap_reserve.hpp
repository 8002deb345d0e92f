#pragma once
// A resident heap reserve for long-running processes (issue 7).
//
// Without it, RSS keeps stepping up for a long time after start-up although nothing leaks:
// Cyclone DDS fills 1 MiB receive buffers (fresh mmaps) page by page, and the writer / reader
// history caches reach a new high-water mark whenever the other side lags a little longer than
// before (bounded by the history depth). Each thread's malloc arena keeps its own high-water mark.
// reserve_heap() makes all of that come out of one pre-touched pool: one arena for all threads,
// no mmap'd chunks, no trimming, and `bytes` allocated, touched and freed at start-up. RSS then
// stays flat until live memory exceeds the reserve, which is what a soak's leak check looks for.
#include <cstddef>
#include <cstdint>
#include <string>

namespace hil::rt {

// Call first thing in main(), before any thread exists (threads keep the arena they started on),
// and again once start-up is done, so that the reserve is free on top of what start-up used.
// Returns a line for the start-up log.
std::string reserve_heap(std::size_t bytes);

// glibc's heap figures (mallinfo2): for reports, to show how much of the reserve was used.
struct HeapFigures {
  uint64_t heap_bytes = 0;    // obtained from the kernel for the heap (all arenas)
  uint64_t in_use_bytes = 0;  // allocated and not freed (heap and mmap'd chunks)
  uint64_t mmap_bytes = 0;    // in mmap'd chunks
};
HeapFigures heap_figures();

}  // namespace hil::rt
