#include "core/allocator_policy.hpp"

#if __has_include(<malloc.h>)
#include <malloc.h>
#endif

namespace meltdem {

void setAllocatorPolicy() {
#if defined(__GLIBC__) && defined(M_MMAP_THRESHOLD)
  // A fixed value also switches off glibc's dynamic adjustment of the threshold.
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
#endif
}

}  // namespace meltdem
