// esr/pipeline/memory_guard.h: runs that cannot fit in the machine's memory are refused before
// anything large is allocated: one past physical memory would swap for hours or be killed, and
// Blender with it.
#pragma once

#include <cstddef>
#include <cstdint>

namespace esr {

/// Bytes of memory a run on `input_faces` faces to `target` vertices needs at its peak, by the
/// estimate check_memory() applies (esr-batch runs files side by side while their sum fits).
double memory_needed(std::size_t input_faces, std::int64_t target);

/// Throws InvalidInputError when a run cannot fit in `machine_bytes` of memory: about 1 kB per
/// input face (the 1.6-million-face feline to 50,000 vertices peaks at 0.94 GB, estimated
/// 1.70 GB) and 2 kB per target vertex.
/// remesh() checks this against the machine's physical memory before it allocates anything large.
void check_memory(std::size_t input_faces, std::int64_t target, double machine_bytes);

/// The machine's physical memory in bytes (8 GB when the system does not say).
double physical_memory();

}  // namespace esr
