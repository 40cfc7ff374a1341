// esr/tracking/patch_pool.h: the pool of patches of paper §4.3-4.4 (docs/DESIGN.md#tracking). Every original
// face f keeps a short list L(f) of the patches that contain it, most recently used first; a
// patch unused for `lifetime` look-ups is freed through a delta-timer list, so memory stays
// bounded however long the remesher runs.
#pragma once

#include "esr/core/stats_fields.h"
#include "esr/tracking/parameterization.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace esr {

struct PatchPoolStats {
    std::size_t lookups = 0;           // find_or_build calls
    std::size_t hits = 0;              // an existing patch contained the three faces
    std::size_t first_element_hits = 0;  // ... and it was the first entry of L(f1)
    std::size_t list_entries_scanned = 0;  // pointer comparisons over all look-ups
    std::size_t built = 0;
    std::size_t build_failures = 0;
    std::size_t tutte_fallbacks = 0;
    std::size_t evicted = 0;
    std::size_t alive = 0, peak_alive = 0;
    std::size_t bytes = 0, peak_bytes = 0;  // memory of live patches and their L(f) entries
    /// Sums the counts of two pools; the peaks add up to a bound on the two pools' joint peak.
    PatchPoolStats& operator+=(const PatchPoolStats& o)
    {
        combine(*this, o);
        return *this;
    }

    /// The names are those of the stats report's "tracking" object, which holds these too.
    template <class Visit>
    static void for_each_field(Visit&& visit)
    {
        using S = PatchPoolStats;
        visit("patch_lookups", &S::lookups);
        visit("patch_hits", &S::hits);
        visit("patch_first_element_hits", &S::first_element_hits);
        visit("patch_list_entries_scanned", &S::list_entries_scanned);
        visit("patches_built", &S::built);
        visit("patch_build_failures", &S::build_failures);
        visit("patch_tutte_fallbacks", &S::tutte_fallbacks);
        visit("patches_evicted", &S::evicted);
        visit("patches_alive", &S::alive);
        visit("patches_peak", &S::peak_alive);
        visit("patch_bytes", &S::bytes);
        visit("patch_peak_bytes", &S::peak_bytes);
    }
};

class PatchPool {
public:
    /// `lifetime` = T of paper §4.4, in clock ticks (one tick per look-up hit or creation).
    PatchPool(const TriMesh& original, std::size_t lifetime, PatchOptions options = {});
    ~PatchPool();
    PatchPool(const PatchPool&) = delete;
    PatchPool& operator=(const PatchPool&) = delete;

    /// A patch containing f1, f2, f3, from L(f1) x L(f2) x L(f3) or newly built; `local`
    /// receives the three faces' local indices. nullptr when no patch can be built (counted).
    /// The pointer stays valid until the next call.
    const Patch* find_or_build(TriMesh::FaceHandle f1, TriMesh::FaceHandle f2, TriMesh::FaceHandle f3,
                               std::array<int, 3>& local);

    const PatchPoolStats& stats() const { return stats_; }
    /// Number of entries in L(f) (for tests).
    std::size_t list_length(TriMesh::FaceHandle f) const { return lists_[f.idx()].size(); }
    /// True when every L(f) entry refers to a live patch that contains f (for tests).
    bool lists_consistent() const;

private:
    struct Entry {
        int patch;       // slot in slots_
        int local_face;  // f's index in that patch
    };
    struct Slot {
        std::unique_ptr<Patch> patch;
        int prev = -1, next = -1;  // delta-timer list, ordered by expiry
        std::int64_t delta = 0;    // expiry minus the predecessor's expiry
        bool listed = false;
    };

    void access(int id);  // one clock tick; re-arms id's timer, evicts expired patches
    void evict(int id);
    void unlink(int id);
    void move_to_front(std::vector<Entry>& list, std::size_t index);
    int find_in(const std::vector<Entry>& list, int patch) const;

    const TriMesh& original_;
    std::size_t lifetime_;
    PatchBuilder builder_;
    std::vector<std::vector<Entry>> lists_;  // L(f) per original face
    std::vector<Slot> slots_;
    std::vector<int> free_slots_;
    int head_ = -1, tail_ = -1;
    std::int64_t total_delta_ = 0;  // Sigma: ticks until the tail expires
    PatchPoolStats stats_;
};

}  // namespace esr
