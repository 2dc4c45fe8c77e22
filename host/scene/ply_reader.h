// zrak's own reader of PLY files (Greg Turk's format, as Paul Bourke's page describes it):
// ascii 1.0, binary_little_endian 1.0 and binary_big_endian 1.0. PLY is how scanned data
// arrives, and Assimp 5.2 aborts, crashes or loops on valid and malformed PLYs alike, so no
// PLY ever reaches Assimp (load_mesh and load_model come here).
//
// What is read
//   - Header: "ply", one "format" line, "comment" and "obj_info" lines anywhere, any elements in
//     any order with any names, properties of the scalar types char uchar short ushort int uint
//     float double (and int8 uint8 int16 uint16 int32 uint32 float32 float64), and list
//     properties whose count is of an integer type. Lines may end in "\r\n".
//   - Element "vertex": x y z (any scalar type, required); nx ny nz (optional, all three or
//     none); texture coordinates as the first complete pair of u/v, s/t, texture_u/texture_v,
//     texture_s/texture_t (optional), kept as in the file. Every other property is skipped.
//   - Element "face": the list property "vertex_indices" (or "vertex_index"), indices of any
//     integer type; a polygon of n > 3 vertices becomes the fan (0, k, k+1), k = 1 … n-2, so
//     face f's triangles follow face f-1's and ids stay in file order. Fewer than 3 indices, a
//     negative index or one >= the vertex count is an error.
//   - Every other element (edges, materials, tristrips, …) is read past and ignored, as are
//     vertex colours (zrak's shading has none).
//   - Vertices are kept as in the file, one Mesh vertex per PLY vertex, unused ones included
//     (Assimp's JoinIdenticalVertices merged identical ones and dropped unused ones).
//   - Normals: the file's when it has them (validate_mesh repairs unusable ones). Otherwise
//     smooth normals: each vertex gets the normalised sum of the unit normals of the
//     non-degenerate triangles around it, summed over every vertex at exactly the same position
//     (so a seam of duplicated vertices stays smooth). That is what Assimp's GenSmoothNormals
//     computes where every face corner is a vertex of its own (OBJ). On an indexed PLY Assimp
//     5.2 in fact gave each vertex the normal of the last face that lists it (all but 4 of the
//     res2 dragon's 100,207 vertices), not a smooth one. Where the sum cancels (a triangle and
//     its reversed copy, as scans have) a vertex takes its largest triangle's normal; a vertex
//     no non-degenerate triangle uses is never hit and gets (0, 0, 1).
//
// Strict: every problem is an InputError naming the source — header problems with their line
// ("FILE:LINE: …"), data problems with the element, its 0-based record and the line (ascii,
// "FILE:LINE: element 'face' record 7 (0-based) of 12: …") or byte offset (binary); a file
// cut short says "FILE: truncated: element 'vertex' N of COUNT …". Before anything is
// allocated the declared counts are checked against the bytes after the header (each record
// takes at least its scalars and list counts, and a face at least 3 indices; in ascii at least
// a character and a separator per value), so a huge count is an error, never an allocation.
// An ascii record is one line; data after the last element (other than white space in ascii)
// is an error. Non-finite positions and texture coordinates are reported by validate_mesh
// (mesh.h) as for every mesh.
#pragma once

#include <cstddef>
#include <string>

#include "host/scene/mesh.h"

namespace zrak {

// Reads the PLY file at `path` into a validated Mesh (validate_mesh has run; source = path).
// Throws InputError naming `path` when the file cannot be read, is malformed or has no
// triangles. A mesh whose triangles are all degenerate is returned (load_mesh rejects it).
Mesh read_ply(const std::string& path);

// The same from `size` bytes in memory; `name` stands for the file in messages and in
// Mesh::source. `data` may be null when `size` is 0. Never reads outside [data, data + size).
Mesh read_ply_memory(const std::string& name, const char* data, size_t size);

}  // namespace zrak
