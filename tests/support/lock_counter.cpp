#include "lock_counter.hpp"

// Condition waits are not wrapped: they need a locked mutex, which is counted, and glibc
// versions their symbols (a plain dlsym would return the old ABI).
#include <dlfcn.h>
#include <pthread.h>
#include <semaphore.h>
#include <time.h>

#include <atomic>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define HIL_INTERPOSE_LOCKS 0
#else
#define HIL_INTERPOSE_LOCKS 1
#endif

namespace {
thread_local bool t_counting = false;
std::atomic<uint64_t> g_locks{0};

inline void note_lock() noexcept {
  if (t_counting) g_locks.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

namespace hil::test {
void start_counting_locks_on_this_thread() noexcept {
  t_counting = true;
}
void stop_counting_locks_on_this_thread() noexcept {
  t_counting = false;
}
uint64_t counted_locks() noexcept {
  return g_locks.load();
}
void reset_counted_locks() noexcept {
  g_locks.store(0);
}
bool counts_locks() noexcept {
  return HIL_INTERPOSE_LOCKS != 0;
}
}  // namespace hil::test

#if HIL_INTERPOSE_LOCKS
// Each wrapper finds the next definition (glibc's) once; dlsym(RTLD_NEXT) takes no lock we wrap
// after the first call.
#define HIL_NEXT(name)                                                                     \
  static const auto next = reinterpret_cast<decltype(&::name)>(::dlsym(RTLD_NEXT, #name)); \
  note_lock()

extern "C" {
int pthread_mutex_lock(pthread_mutex_t* m) {
  HIL_NEXT(pthread_mutex_lock);
  return next(m);
}
int pthread_mutex_trylock(pthread_mutex_t* m) {
  HIL_NEXT(pthread_mutex_trylock);
  return next(m);
}
int pthread_mutex_timedlock(pthread_mutex_t* m, const timespec* t) {
  HIL_NEXT(pthread_mutex_timedlock);
  return next(m, t);
}
int pthread_rwlock_rdlock(pthread_rwlock_t* l) {
  HIL_NEXT(pthread_rwlock_rdlock);
  return next(l);
}
int pthread_rwlock_wrlock(pthread_rwlock_t* l) {
  HIL_NEXT(pthread_rwlock_wrlock);
  return next(l);
}
int pthread_rwlock_tryrdlock(pthread_rwlock_t* l) {
  HIL_NEXT(pthread_rwlock_tryrdlock);
  return next(l);
}
int pthread_rwlock_trywrlock(pthread_rwlock_t* l) {
  HIL_NEXT(pthread_rwlock_trywrlock);
  return next(l);
}
int pthread_spin_lock(pthread_spinlock_t* l) {
  HIL_NEXT(pthread_spin_lock);
  return next(l);
}
int sem_wait(sem_t* s) {
  HIL_NEXT(sem_wait);
  return next(s);
}
int sem_timedwait(sem_t* s, const timespec* t) {
  HIL_NEXT(sem_timedwait);
  return next(s, t);
}
}
#endif
