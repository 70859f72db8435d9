#pragma once
// The C library's allocator tuned for KinFrame's pattern: every trial allocates and frees
// streams of a few megabytes, on every core. glibc serves blocks above 128 KiB (its dynamic
// threshold grows only slowly) with fresh mmap'd pages and returns them on free, so each
// trial's arrays are page-faulted in again, which on a virtual machine costs more than the
// processing itself (the signal step of one trial: 40 ms instead of 8). Keeping such blocks in
// the heap and not trimming it below 1 GiB reuses the pages; the peak memory is unchanged.

#include <cstddef>

namespace kinframe {

/// Call once at program start (the command line, the window, the benchmarks). No effect
/// outside glibc.
void tuneAllocator();

/// Asks the kernel to back [data, data + bytes) with transparent huge pages, for a large buffer
/// about to be filled for the first time (a big recording's samples): 2 MiB page faults instead
/// of 4 KiB ones, about 500 times fewer. Only for blocks of 8 MiB and more; no effect outside
/// Linux or when the kernel's transparent huge pages are off.
void adviseHugePages(void* data, size_t bytes);

} // namespace kinframe
