#include "esr/tracking/patch_pool.h"

#include "esr/core/errors.h"

#include <algorithm>

namespace esr {

PatchPool::PatchPool(const TriMesh& original, std::size_t lifetime, PatchOptions options)
    : original_(original), lifetime_(std::max<std::size_t>(lifetime, 1)), builder_(original, options),
      lists_(original.n_faces())
{
}

PatchPool::~PatchPool() = default;

int PatchPool::find_in(const std::vector<Entry>& list, int patch) const
{
    for (std::size_t i = 0; i < list.size(); ++i)
        if (list[i].patch == patch) return static_cast<int>(i);
    return -1;
}

void PatchPool::move_to_front(std::vector<Entry>& list, std::size_t index)
{
    std::rotate(list.begin(), list.begin() + static_cast<std::ptrdiff_t>(index),
                list.begin() + static_cast<std::ptrdiff_t>(index) + 1);
}

void PatchPool::unlink(int id)
{
    Slot& s = slots_[id];
    if (s.next >= 0) {
        slots_[s.next].delta += s.delta;  // the successor keeps its expiry
        slots_[s.next].prev = s.prev;
    } else {
        total_delta_ -= s.delta;
        tail_ = s.prev;
    }
    if (s.prev >= 0) slots_[s.prev].next = s.next;
    else head_ = s.next;
    s.prev = s.next = -1;
    s.listed = false;
}

// The delta-timer list of paper §4.4 (the operating-system technique it cites, Tanenbaum): one
// tick per access, O(1) per event.
void PatchPool::access(int id)
{
    if (slots_[id].listed) unlink(id);
    if (head_ >= 0) {
        slots_[head_].delta -= 1;
        total_delta_ -= 1;
        // unlink() carries an expired head's overshoot (delta <= 0) over to its successor
        while (head_ >= 0 && slots_[head_].delta <= 0) {
            const int expired = head_;
            unlink(expired);
            evict(expired);
        }
    }
    // append at the tail: every patch has the same lifetime, so the list stays in expiry order
    Slot& s = slots_[id];
    s.delta = static_cast<std::int64_t>(lifetime_) - total_delta_;
    s.prev = tail_;
    s.next = -1;
    s.listed = true;
    if (tail_ >= 0) slots_[tail_].next = id;
    else head_ = id;
    tail_ = id;
    total_delta_ = static_cast<std::int64_t>(lifetime_);
}

void PatchPool::evict(int id)
{
    Slot& s = slots_[id];
    for (auto f : s.patch->faces) {
        auto& list = lists_[f.idx()];
        const int i = find_in(list, id);
        if (i >= 0) list.erase(list.begin() + i);
    }
    stats_.bytes -= s.patch->memory_bytes() + s.patch->faces.size() * sizeof(Entry);
    s.patch.reset();
    free_slots_.push_back(id);
    ++stats_.evicted;
    --stats_.alive;
}

const Patch* PatchPool::find_or_build(TriMesh::FaceHandle f1, TriMesh::FaceHandle f2, TriMesh::FaceHandle f3,
                                      std::array<int, 3>& local)
{
    ++stats_.lookups;
    auto& l1 = lists_[f1.idx()];
    auto& l2 = lists_[f2.idx()];
    auto& l3 = lists_[f3.idx()];
    for (std::size_t i = 0; i < l1.size(); ++i) {
        const int id = l1[i].patch;
        stats_.list_entries_scanned += 1;
        const int j = find_in(l2, id);
        stats_.list_entries_scanned += j < 0 ? l2.size() : static_cast<std::size_t>(j) + 1;
        if (j < 0) continue;
        const int k = find_in(l3, id);
        stats_.list_entries_scanned += k < 0 ? l3.size() : static_cast<std::size_t>(k) + 1;
        if (k < 0) continue;
        local = {l1[i].local_face, l2[j].local_face, l3[k].local_face};
        ++stats_.hits;
        if (i == 0) ++stats_.first_element_hits;
        move_to_front(l1, i);
        if (&l2 != &l1) move_to_front(l2, static_cast<std::size_t>(j));
        if (&l3 != &l1 && &l3 != &l2) move_to_front(l3, static_cast<std::size_t>(k));
        access(id);
        return slots_[id].patch.get();
    }

    auto patch = std::make_unique<Patch>();
    PatchFailure failure = PatchFailure::None;
    if (!builder_.build(f1, f2, f3, *patch, failure)) {
        ++stats_.build_failures;
        return nullptr;
    }
    int id;
    if (!free_slots_.empty()) {
        id = free_slots_.back();
        free_slots_.pop_back();
    } else {
        id = static_cast<int>(slots_.size());
        slots_.emplace_back();
    }
    slots_[id].patch = std::move(patch);
    const Patch& p = *slots_[id].patch;
    local = {-1, -1, -1};
    for (int i = 0; i < static_cast<int>(p.faces.size()); ++i) {
        const auto f = p.faces[i];
        auto& list = lists_[f.idx()];
        list.insert(list.begin(), Entry{id, i});
        if (f == f1) local[0] = i;
        if (f == f2) local[1] = i;
        if (f == f3) local[2] = i;
    }
    ESR_CHECK(local[0] >= 0 && local[1] >= 0 && local[2] >= 0, "a new patch lacks one of its seed faces");
    ++stats_.built;
    stats_.tutte_fallbacks += p.used_tutte_fallback;
    ++stats_.alive;
    stats_.peak_alive = std::max(stats_.peak_alive, stats_.alive);
    stats_.bytes += p.memory_bytes() + p.faces.size() * sizeof(Entry);
    stats_.peak_bytes = std::max(stats_.peak_bytes, stats_.bytes);
    access(id);
    return slots_[id].patch.get();
}

bool PatchPool::lists_consistent() const
{
    for (std::size_t f = 0; f < lists_.size(); ++f)
        for (const Entry& e : lists_[f]) {
            if (e.patch < 0 || e.patch >= static_cast<int>(slots_.size()) || !slots_[e.patch].patch) return false;
            const Patch& p = *slots_[e.patch].patch;
            if (e.local_face < 0 || e.local_face >= static_cast<int>(p.faces.size())) return false;
            if (p.faces[e.local_face].idx() != static_cast<int>(f)) return false;
        }
    return true;
}

}  // namespace esr
