#pragma once
// Counts lock operations (pthread mutex, rwlock, spinlock, semaphore wait) made by
// threads that opted in. Linking this OBJECT library interposes those pthread functions for the
// whole executable, including calls made from shared libraries (Cyclone DDS, spdlog, libstdc++'s
// std::mutex). glibc's internal locks (stdio, malloc arenas) are not reachable this way; malloc
// is covered by alloc_counter. Not available in sanitizer builds, whose runtimes intercept the same
// functions.
#include <cstdint>

namespace hil::test {

void start_counting_locks_on_this_thread() noexcept;
void stop_counting_locks_on_this_thread() noexcept;
uint64_t counted_locks() noexcept;
void reset_counted_locks() noexcept;
bool counts_locks() noexcept;  // false in sanitizer builds (nothing is interposed)

}  // namespace hil::test
