#include "alloc_guard.hpp"

#include <cstdlib>

namespace {
thread_local bool g_counting = false;
thread_local std::size_t g_count = 0;
inline void note() noexcept {
  if (g_counting) ++g_count;
}
}  // namespace

#if defined(__SANITIZE_ADDRESS__) || defined(LOADERSIM_ASAN)
// Under AddressSanitizer the runtime owns malloc: count through its allocation hook, which sees every path
// (malloc, calloc, realloc, aligned and sized new alike) instead of interposing malloc.
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*, std::size_t),
                                                         void (*free_hook)(const volatile void*));
namespace {
void on_malloc(const volatile void*, std::size_t) { note(); }
void on_free(const volatile void*) {}
// the runtime installs a pair only (a null hook is refused, and it returns 0): without it nothing would count
const int g_hooks = __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free) ? 1 : (std::abort(), 0);
}  // namespace
#else
// glibc's own entry points, so the interposed allocator can forward without dlsym.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
}

extern "C" {
void* malloc(std::size_t size) {
  note();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  note();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  note();
  return __libc_realloc(p, size);
}
// the aligned entry points too; libstdc++'s aligned operator new goes through aligned_alloc
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  note();
  return __libc_memalign(alignment, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  note();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  note();
  if (alignment < sizeof(void*) || (alignment & (alignment - 1)) != 0) return 22;  // EINVAL
  void* p = __libc_memalign(alignment, size);
  if (p == nullptr && size != 0) return 12;  // ENOMEM
  *out = p;
  return 0;
}
}
#endif

namespace loadersim::test {
std::size_t allocation_count() noexcept { return g_count; }
AllocationCounter::AllocationCounter() noexcept : start_(g_count) { g_counting = true; }
AllocationCounter::~AllocationCounter() { g_counting = false; }
std::size_t AllocationCounter::count() const noexcept { return g_count - start_; }
}  // namespace loadersim::test
