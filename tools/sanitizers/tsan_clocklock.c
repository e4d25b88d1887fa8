// File: tools/sanitizers/tsan_clocklock.c
// pthread_mutex_clocklock for ThreadSanitizer runs, preloaded by scripts/sanitize.sh (tsan).
//
// g++ 12's TSan (libtsan.so.2) does not intercept pthread_mutex_clocklock, with which glibc 2.36
// implements std::timed_mutex::try_lock_until(steady_clock). Fast DDS 2.9 takes its timed mutexes
// that way (a DataReader's take, its writers' sends, discovery), so TSan never saw those locks: it
// reported their unlocks as "unlock of an unlocked mutex" and the data they guard as raced (a
// sample's payload freed by Fast DDS' receive thread while a take deserialized it). This
// definition comes first in the search order and locks by pthread_mutex_timedlock, which TSan does
// intercept, with the deadline carried over to CLOCK_REALTIME. A jump of the real-time clock during
// the wait would move the deadline: a test-only compromise, never in a product build.
#define _GNU_SOURCE
#include <pthread.h>
#include <time.h>

int pthread_mutex_clocklock(pthread_mutex_t* mutex, clockid_t clock,
                            const struct timespec* deadline) {
  struct timespec now_on_clock;
  struct timespec now_real;
  clock_gettime(clock, &now_on_clock);
  clock_gettime(CLOCK_REALTIME, &now_real);
  const long long kNsPerS = 1000000000LL;
  long long left_ns = (deadline->tv_sec - now_on_clock.tv_sec) * kNsPerS +
                      (deadline->tv_nsec - now_on_clock.tv_nsec);
  if (left_ns < 0) left_ns = 0;
  const long long real_ns = now_real.tv_sec * kNsPerS + now_real.tv_nsec + left_ns;
  const struct timespec real_deadline = {.tv_sec = real_ns / kNsPerS, .tv_nsec = real_ns % kNsPerS};
  return pthread_mutex_timedlock(mutex, &real_deadline);
}
