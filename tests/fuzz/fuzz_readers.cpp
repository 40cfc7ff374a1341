// Fuzz target of the readers and writers: the first byte picks the format (OFF, OBJ, PLY, STL),
// the rest is the file. A file is refused (false and a message, or InvalidInputError from the
// checks), or it is a mesh that every writer writes and the OFF reader reads back with the same
// counts. Anything else (another exception, a sanitizer report, a count that changes) is a bug.
#include "esr/core/errors.h"
#include "esr/io/mesh_formats.h"
#include "esr/io/mesh_io.h"
#include "esr/io/stl_format.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace {

[[noreturn]] void bug(const char* what)
{
    std::fprintf(stderr, "fuzz_readers: %s\n", what);
    std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    if (size == 0) return 0;
    const std::string bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
    esr::FileMesh file;
    std::string error;
    bool ok = false;
    switch (data[0] % 4) {
    case 0: ok = esr::read_off(bytes, file, error); break;
    case 1: ok = esr::read_obj(bytes, file, error); break;
    case 2: ok = esr::read_ply(bytes, file, error); break;
    default: ok = esr::read_stl(bytes, file, error); break;
    }
    if (!ok) {
        if (error.empty()) bug("a refusal without a message");
        return 0;
    }
    esr::InputMesh input;
    try {
        input = esr::build_mesh(file.soup, file.source_face_of);
    } catch (const esr::InvalidInputError& e) {
        if (std::string(e.what()).empty()) bug("a refusal without a message");
        return 0;
    }
    // every writer, and the OFF text read back as the same mesh
    const std::string off = esr::off_text(input.mesh);
    (void)esr::obj_text(input.mesh);
    (void)esr::ply_text(input.mesh);
    try {
        (void)esr::stl_bytes(input.mesh);
    } catch (const esr::InvalidInputError&) {  // float32 cannot hold it: refused, not written
    }
    esr::FileMesh again;
    if (!esr::read_off(off, again, error)) bug("the OFF written cannot be read back");
    const esr::InputMesh back = esr::build_mesh(again.soup, again.source_face_of);
    if (back.mesh.n_vertices() != input.mesh.n_vertices() || back.mesh.n_faces() != input.mesh.n_faces())
        bug("the OFF written reads back with other counts");
    for (auto v : input.mesh.vertices())
        if (back.mesh.point(v) != input.mesh.point(v)) bug("the OFF written reads back with other coordinates");
    return 0;
}
