// esr/pipeline/result_check.h: the result checks itself before anyone sees it. remesh() calls
// check_result() once, on the mesh it is about to return; a result that fails is an error
// naming what broke, never a file written or an object shown (docs/DESIGN.md#result-check).
#pragma once

#include "esr/core/mesh.h"
#include "esr/core/tuning.h"
#include "esr/metrics/metrics.h"

#include <cstdint>
#include <string>
#include <vector>

namespace esr {

/// What a result must keep of its input.
struct ResultPromise {
    Topology topology;              // components, boundary loops and genus of the input
    std::int64_t target_vertex_count = 0;
    double vertex_count_tolerance = Tuning{}.vertex_count_tolerance;  // a fraction of the target
    std::string count_stop_reason;  // why the count was missed above the target, when known
};

/// How far a vertex count may be from `target` before the count is brought back
/// (restore_vertex_count): `fraction` of it, rounded down, so exact below 1 / fraction. The
/// result check allows one vertex where that is less.
std::int64_t vertex_count_tolerance(std::int64_t target, double fraction);

/// Every promise `result` breaks, one readable sentence each (empty when it keeps them all):
/// a non-finite coordinate, a vertex in no face, a non-manifold vertex (its faces form several
/// fans), components, boundary loops or genus other than the input's, a vertex count farther
/// from the target than the tolerance (and than one vertex), followed by the count's stop reason
/// when the count is above the target.
std::vector<std::string> broken_promises(const TriMesh& result, const ResultPromise& promise);

/// Throws RemeshError naming every broken promise ("the result is not what was asked: ...").
void check_result(const TriMesh& result, const ResultPromise& promise);

}  // namespace esr
