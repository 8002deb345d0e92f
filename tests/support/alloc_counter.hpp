#pragma once
// Counts heap allocations made by threads that opted in. Linking this library replaces the global
// operator new/delete (and, outside sanitizer builds, malloc/calloc/realloc/free), so an allocation
// hidden inside a library call is counted too.
#include <cstdint>

namespace hil::test {

void start_counting_this_thread() noexcept;
void stop_counting_this_thread() noexcept;
uint64_t counted_allocations() noexcept;  // allocations by counting threads since start
void reset_counted_allocations() noexcept;
// True when malloc itself is interposed (not in ASan/TSan builds, whose runtimes own malloc).
bool counts_malloc() noexcept;

}  // namespace hil::test
