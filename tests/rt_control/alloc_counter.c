/* Counting allocator, linked as a shared library ahead of libc so it interposes on every
 * allocation in the process (ours, liblcm's and glib's). Forwards to glibc's __libc_*. */
#include <errno.h>
#include <stddef.h>

extern void *__libc_malloc(size_t);
extern void *__libc_calloc(size_t, size_t);
extern void *__libc_realloc(void *, size_t);
extern void *__libc_memalign(size_t, size_t);
extern void __libc_free(void *);

static volatile int g_on = 0;
static volatile long g_allocs = 0, g_frees = 0;

void alloc_counter_start(void) { g_allocs = 0, g_frees = 0, g_on = 1; }
void alloc_counter_stop(void) { g_on = 0; }
long alloc_counter_allocs(void) { return g_allocs; }
long alloc_counter_frees(void) { return g_frees; }

void *malloc(size_t n) {
  if (g_on) __atomic_add_fetch(&g_allocs, 1, __ATOMIC_RELAXED);
  return __libc_malloc(n);
}
void *calloc(size_t a, size_t b) {
  if (g_on) __atomic_add_fetch(&g_allocs, 1, __ATOMIC_RELAXED);
  return __libc_calloc(a, b);
}
void *realloc(void *p, size_t n) {
  if (g_on) __atomic_add_fetch(&g_allocs, 1, __ATOMIC_RELAXED);
  return __libc_realloc(p, n);
}
void *memalign(size_t a, size_t n) {
  if (g_on) __atomic_add_fetch(&g_allocs, 1, __ATOMIC_RELAXED);
  return __libc_memalign(a, n);
}
void *aligned_alloc(size_t a, size_t n) { return memalign(a, n); }
int posix_memalign(void **out, size_t a, size_t n) {
  void *p = memalign(a, n);
  if (!p) return ENOMEM;
  *out = p;
  return 0;
}
void free(void *p) {
  if (g_on && p) __atomic_add_fetch(&g_frees, 1, __ATOMIC_RELAXED);
  __libc_free(p);
}
