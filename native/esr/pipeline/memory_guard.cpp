#include "esr/pipeline/memory_guard.h"

#include "esr/core/errors.h"

#include <unistd.h>

#include <iomanip>
#include <sstream>
#include <string>

namespace esr {

namespace {

// Bytes of memory one output vertex needs, measured generously (mesh, properties, queues).
constexpr double kBytesPerVertex = 2048.0;
// Bytes one input face needs: M_O, its PN offsets (49 bytes), features, the work mesh's copy
// and the relocation slabs' patch lists. An upper bound: the 1.6-million-face feline remeshed
// to 50,000 vertices in two slabs peaks at 0.94 GB, its file and soup included, where this
// estimate says 1.70 GB; each slab beyond two adds about 65 bytes a face (docs/DESIGN.md#memory-guard,
// docs/DESIGN.md#slabs).
constexpr double kBytesPerInputFace = 1000.0;

std::string gigabytes(double bytes)
{
    std::ostringstream s;
    s << std::fixed << std::setprecision(1) << bytes / 1e9 << " GB";
    return s.str();
}

}  // namespace

double memory_needed(std::size_t input_faces, std::int64_t target)
{
    return static_cast<double>(input_faces) * kBytesPerInputFace + static_cast<double>(target) * kBytesPerVertex;
}

void check_memory(std::size_t input_faces, std::int64_t target, double machine_bytes)
{
    const double for_target = static_cast<double>(target) * kBytesPerVertex;
    if (for_target > machine_bytes || target >= (std::int64_t(1) << 30))
        throw InvalidInputError("target_vertex_count = " + std::to_string(target) +
                                " is more than this machine can hold (about " +
                                std::to_string(static_cast<long long>(machine_bytes / kBytesPerVertex)) + " vertices)");
    // A run past physical memory would swap for hours or be killed, and Blender with it.
    const double needed = memory_needed(input_faces, target);
    if (needed > machine_bytes)
        throw InvalidInputError("remeshing " + std::to_string(input_faces) + " faces needs about " + gigabytes(needed) +
                                ", more than this machine's " + gigabytes(machine_bytes) +
                                " of memory: reduce the input first (e.g. Blender's Decimate modifier)");
}

double physical_memory()
{
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
    return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 8e9;
}

}  // namespace esr
