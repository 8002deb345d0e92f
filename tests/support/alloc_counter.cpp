#include "alloc_counter.hpp"

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define HIL_INTERPOSE_MALLOC 0
#else
#define HIL_INTERPOSE_MALLOC 1
#endif

namespace {
// Constant-initialised TLS: reading it never allocates, even from inside malloc.
thread_local bool t_counting = false;
std::atomic<uint64_t> g_count{0};

// HIL_TRAP_ALLOC=1 in the environment raises SIGTRAP at a counted allocation, so a debugger
// shows where it came from.
bool trap_requested() noexcept {
  static const bool trap = [] {
    const bool was = t_counting;
    t_counting = false;
    const char* v = std::getenv("HIL_TRAP_ALLOC");
    t_counting = was;
    return v != nullptr && v[0] == '1';
  }();
  return trap;
}

inline void note_allocation() noexcept {
  if (t_counting) {
    g_count.fetch_add(1, std::memory_order_relaxed);
    if (trap_requested()) std::raise(SIGTRAP);
  }
}
}  // namespace

namespace hil::test {
void start_counting_this_thread() noexcept {
  t_counting = true;
}
void stop_counting_this_thread() noexcept {
  t_counting = false;
}
uint64_t counted_allocations() noexcept {
  return g_count.load();
}
void reset_counted_allocations() noexcept {
  g_count.store(0);
}
bool counts_malloc() noexcept {
  return HIL_INTERPOSE_MALLOC != 0;
}
}  // namespace hil::test

#if HIL_INTERPOSE_MALLOC
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
void* __libc_memalign(std::size_t, std::size_t);

void* malloc(std::size_t n) {
  note_allocation();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t m) {
  note_allocation();
  return __libc_calloc(n, m);
}
void* realloc(void* p, std::size_t n) {
  note_allocation();
  return __libc_realloc(p, n);
}
void free(void* p) {
  if (p != nullptr) note_allocation();
  __libc_free(p);
}
}
#define HIL_RAW_ALLOC(n) __libc_malloc(n)
#define HIL_RAW_FREE(p) __libc_free(p)
#define HIL_RAW_ALIGNED(a, n) __libc_memalign(a, n)
#else
#define HIL_RAW_ALLOC(n) std::malloc(n)
#define HIL_RAW_FREE(p) std::free(p)
#define HIL_RAW_ALIGNED(a, n) std::aligned_alloc(a, ((n) + (a)-1) / (a) * (a))
#endif

// operator new/delete: counted in every build (the sanitizers allow replacing them).
void* operator new(std::size_t n) {
  note_allocation();
  if (void* p = HIL_RAW_ALLOC(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  return operator new(n);
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  note_allocation();
  return HIL_RAW_ALLOC(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept {
  return operator new(n, t);
}
void* operator new(std::size_t n, std::align_val_t a) {
  note_allocation();
  if (void* p = HIL_RAW_ALIGNED(static_cast<std::size_t>(a), n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return operator new(n, a);
}
void operator delete(void* p) noexcept {
  if (p != nullptr) note_allocation();
  HIL_RAW_FREE(p);
}
void operator delete[](void* p) noexcept {
  operator delete(p);
}
void operator delete(void* p, std::size_t) noexcept {
  operator delete(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  operator delete(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  operator delete(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  operator delete(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  operator delete(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  operator delete(p);
}
