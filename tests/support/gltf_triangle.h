// A glTF 2.0 fragment for tests that write their own .gltf: one buffer holding the triangle
// (0,0,0) (1,0,0) (0,1,0) as three float32 vec3, its buffer view and its accessor (index 0).
#pragma once

namespace zrak::test {

constexpr const char* kGltfTriangleBuffers = R"(
    "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}],
    "bufferViews": [{"buffer": 0, "byteLength": 36}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                   "min": [0, 0, 0], "max": [1, 1, 0]}],)";

}  // namespace zrak::test
