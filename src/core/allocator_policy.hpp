#pragma once
// Process-wide heap policy, set once at start-up before any particle array exists.
// glibc raises its mmap threshold each time a large block is freed, so after the first
// rebuild the list, history and ghost arrays are carved from the main heap and the holes
// they leave are never returned: on 100,000 beads x 2 ranks, 2,000 steps, the peak RSS
// falls from 1,742 to 1,510 bytes per bead with a fixed 1 MiB threshold (wall time
// unchanged within noise; docs/performance.md, "Memory"). Blocks of 1 MiB and more are
// mmapped and go back to the system when freed; a 128 KiB threshold, or freeing the
// per-pair arrays at every rebuild, saved more but cost 5 to 8 % in page faults. No
// effect outside glibc.
namespace meltdem {
void setAllocatorPolicy();
}  // namespace meltdem
