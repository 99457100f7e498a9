// Process-wide allocator setting for the programs (the library leaves the
// allocator alone: that is the application's choice).
#ifndef DAQM_TOOLS_MALLOC_TUNING_H
#define DAQM_TOOLS_MALLOC_TUNING_H

#include <cstdlib>  // defines __GLIBC__ where it applies
#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace daqm_tool {

/// Blocks of a megabyte or more get their own mapping, so that freeing one
/// returns it to the system at once. glibc raises its threshold to the size
/// of each mapped block freed (up to 32 MB); after that the pipeline's
/// per-stage arrays (1-30 MB each at 844k triangles) stayed resident once
/// freed, and `daqm remesh` peaked at 509 MB of resident memory for 480 MB
/// of live data.
inline void return_freed_blocks_promptly() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
#endif
}

} // namespace daqm_tool

#endif
