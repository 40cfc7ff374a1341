#include "esr/pipeline/result_check.h"

#include "esr/core/errors.h"
#include "esr/core/problem_list.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <sstream>

namespace esr {
namespace {

void report(const ProblemList& problems, std::vector<std::string>& out)
{
    if (problems.count() > 0) out.push_back(problems.message());
}

template <class T>
void compare(std::vector<std::string>& out, const char* what, T result, T input)
{
    if (result == input) return;
    std::ostringstream s;
    s << what << " " << result << " (the input has " << input << ")";
    out.push_back(s.str());
}

}  // namespace

std::int64_t vertex_count_tolerance(std::int64_t target, double fraction)
{
    return static_cast<std::int64_t>(std::floor(fraction * static_cast<double>(target)));
}

std::vector<std::string> broken_promises(const TriMesh& result, const ResultPromise& promise)
{
    std::vector<std::string> broken;

    // geometry: a NaN or an infinity would reach the caller's scene or file
    ProblemList non_finite("vertices have a non-finite coordinate");
    for (auto v : result.vertices()) {
        const Vec3& p = result.point(v);
        if (std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2])) continue;
        std::ostringstream s;
        s << "vertex " << v.idx() << " = (" << p[0] << ", " << p[1] << ", " << p[2] << ")";
        non_finite.add(s.str());
    }
    report(non_finite, broken);

    // manifold: every vertex in one fan of faces. A vertex's outgoing halfedges that its
    // circulation does not reach, or more than one boundary gap, mean several fans.
    std::vector<int> outgoing(result.n_vertices(), 0), gaps(result.n_vertices(), 0);
    for (auto h : result.halfedges()) {
        const int from = result.from_vertex_handle(h).idx();
        ++outgoing[from];
        if (result.is_boundary(h)) ++gaps[from];
    }
    ProblemList isolated("vertices belong to no face"), several_fans("vertices are non-manifold (their faces form several fans)");
    for (auto v : result.vertices()) {
        const std::string where = "vertex " + std::to_string(v.idx());
        if (outgoing[v.idx()] == 0 || gaps[v.idx()] == outgoing[v.idx()]) isolated.add(where);
        else if (gaps[v.idx()] > 1 || valence(result, v) != outgoing[v.idx()]) several_fans.add(where);
    }
    report(isolated, broken);
    report(several_fans, broken);

    // topology: what the paper's local operations keep (§3)
    const Topology t = measure_topology(result);
    compare(broken, "components", t.components, promise.topology.components);
    compare(broken, "boundary loops", t.boundary_loops, promise.topology.boundary_loops);
    compare(broken, "genus", t.genus, promise.topology.genus);

    // the vertex count asked for (§3.4)
    std::int64_t count = 0;
    for (auto v : result.vertices()) {
        (void)v;
        ++count;
    }
    const std::int64_t target = promise.target_vertex_count;
    const std::int64_t allowed = std::max<std::int64_t>(1, vertex_count_tolerance(target, promise.vertex_count_tolerance));
    if (std::llabs(count - target) > allowed) {
        std::ostringstream s;
        s << count << " vertices for a target of " << target << " (" << std::showpos << std::fixed
          << std::setprecision(1) << 100.0 * static_cast<double>(count - target) / static_cast<double>(target)
          << std::noshowpos << " %; the promise is within " << std::defaultfloat
          << 100.0 * promise.vertex_count_tolerance << " % or one vertex)";
        if (count > target && !promise.count_stop_reason.empty()) s << ": " << promise.count_stop_reason;
        broken.push_back(s.str());
    }
    return broken;
}

void check_result(const TriMesh& result, const ResultPromise& promise)
{
    const std::vector<std::string> broken = broken_promises(result, promise);
    if (broken.empty()) return;
    std::string message = "the result is not what was asked, so it is not returned: ";
    for (std::size_t i = 0; i < broken.size(); ++i) message += (i ? "; " : "") + broken[i];
    throw RemeshError(message);
}

}  // namespace esr
