// Device texture sampling (kernels/lib/texture.cl) against the host references sample_bilinear
// and sample_trilinear.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

#include "host/cl/program.h"
#include "host/device/flatten.h"
#include "host/scene/texture.h"
#include "tests/support/cl_fixture.h"

using namespace zrak;

TEST_CASE("device bilinear sampling equals the host reference for every wrap mode", "[cl]") {
  ClContext& cl = test_cl_context();
  std::mt19937 rng(41);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f), wide(-3.0f, 3.0f);

  // Textures of odd shapes, both channel counts, every wrap mode.
  std::vector<Texture> textures;
  const int shapes[][2] = {{1, 1}, {2, 3}, {5, 4}, {16, 7}};
  for (const auto& shape : shapes)
    for (const int channels : {1, 3})
      for (const TextureWrap wrap : {TextureWrap::kRepeat, TextureWrap::kClamp, TextureWrap::kMirror}) {
        Texture t;
        t.width = shape[0];
        t.height = shape[1];
        t.channels = channels;
        t.wrap = wrap;
        t.texels.resize(size_t(t.width) * t.height * channels);
        for (float& v : t.texels) v = u01(rng);
        textures.push_back(t);
      }
  const DevTextureSet set = flatten_textures(textures);

  // Random coordinates in [-3, 3], texel centres and edges exactly, huge values and NaN.
  std::vector<zk_f4> queries;
  std::vector<Vec2> uvs;
  std::vector<uint32_t> which;
  auto add = [&](uint32_t t, Vec2 uv) {
    queries.push_back({ZK_AS_FLOAT(t), uv.x, uv.y, 0.0f});  // lod 0: level 0
    uvs.push_back(uv);
    which.push_back(t);
  };
  for (uint32_t t = 0; t < textures.size(); ++t) {
    for (int i = 0; i < 2000; ++i) add(t, {wide(rng), wide(rng)});
    for (int x = 0; x < textures[t].width; ++x)
      add(t, {(x + 0.5f) / textures[t].width, 0.0f}), add(t, {float(x) / textures[t].width, 1.0f});
    add(t, {1e20f, -1e20f});
    add(t, {std::numeric_limits<float>::quiet_NaN(), 0.5f});
  }

  ClBuffer<zk_f4> q_buf(cl, queries.size()), out_buf(cl, queries.size());
  ClBuffer<DevTexture> t_buf;
  ClBuffer<float> texel_buf;
  q_buf.upload(cl, queries);
  t_buf.upload(cl, set.descriptors);
  texel_buf.upload(cl, set.texels);
  Kernel k(cl.program(), "sample_textures");
  k.set_args(q_buf, out_buf, static_cast<zk_u32>(queries.size()), t_buf, texel_buf);
  k.run(cl, queries.size());
  const std::vector<zk_f4> out = out_buf.download(cl);

  size_t exact = 0;
  for (size_t i = 0; i < queries.size(); ++i) {
    const Vec3 ref = sample_bilinear(textures[which[i]], uvs[i]);
    CAPTURE(i, which[i], uvs[i].x, uvs[i].y, ref.x, out[i].x);
    REQUIRE(std::isfinite(out[i].x));
    CHECK(std::fabs(out[i].x - ref.x) <= 1e-6f);
    CHECK(std::fabs(out[i].y - ref.y) <= 1e-6f);
    CHECK(std::fabs(out[i].z - ref.z) <= 1e-6f);
    exact += out[i].x == ref.x && out[i].y == ref.y && out[i].z == ref.z;
  }
  // Same IEEE operations in the same order: on PoCL every sample is bit-identical.
  if (cl.device().type & CL_DEVICE_TYPE_CPU) CHECK(exact == queries.size());
}

TEST_CASE("device trilinear sampling equals the host reference at given (uv, lod)", "[cl]") {
  ClContext& cl = test_cl_context();
  std::mt19937 rng(47);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f), wide(-3.0f, 3.0f), lods(-2.0f, 9.0f);

  // Mip chains of square, odd and thin shapes, both channel counts, every wrap mode.
  std::vector<Texture> textures;
  const int shapes[][2] = {{1, 1}, {5, 3}, {16, 7}, {64, 64}, {1, 37}};
  for (const auto& shape : shapes)
    for (const int channels : {1, 3})
      for (const TextureWrap wrap : {TextureWrap::kRepeat, TextureWrap::kClamp, TextureWrap::kMirror}) {
        Texture t;
        t.width = shape[0];
        t.height = shape[1];
        t.channels = channels;
        t.wrap = wrap;
        t.texels.resize(size_t(t.width) * t.height * channels);
        for (float& v : t.texels) v = u01(rng);
        build_mip_levels(t);
        textures.push_back(t);
      }
  const DevTextureSet set = flatten_textures(textures);
  for (size_t i = 0; i < textures.size(); ++i)
    CHECK(set.descriptors[i].levels == 1 + textures[i].mips.size());

  // Random coordinates and levels (below 0, whole, fractional, past the last), inf and NaN.
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  std::vector<zk_f4> queries;
  for (uint32_t t = 0; t < textures.size(); ++t) {
    for (int i = 0; i < 1500; ++i) queries.push_back({ZK_AS_FLOAT(t), wide(rng), wide(rng), lods(rng)});
    for (int level = 0; level <= int(textures[t].mips.size()) + 1; ++level)
      queries.push_back({ZK_AS_FLOAT(t), u01(rng), u01(rng), float(level)});
    for (const float lod : {-inf, inf, nan}) queries.push_back({ZK_AS_FLOAT(t), u01(rng), u01(rng), lod});
  }

  ClBuffer<zk_f4> q_buf(cl, queries.size()), out_buf(cl, queries.size());
  ClBuffer<DevTexture> t_buf;
  ClBuffer<float> texel_buf;
  q_buf.upload(cl, queries);
  t_buf.upload(cl, set.descriptors);
  texel_buf.upload(cl, set.texels);
  Kernel k(cl.program(), "sample_textures");
  k.set_args(q_buf, out_buf, static_cast<zk_u32>(queries.size()), t_buf, texel_buf);
  k.run(cl, queries.size());
  const std::vector<zk_f4> out = out_buf.download(cl);

  size_t exact = 0, minified = 0;
  for (size_t i = 0; i < queries.size(); ++i) {
    const zk_f4 q = queries[i];
    const Vec3 ref = sample_trilinear(textures[ZK_AS_U32(q.x)], {q.y, q.z}, q.w);
    CAPTURE(i, ZK_AS_U32(q.x), q.y, q.z, q.w, ref.x, out[i].x);
    REQUIRE(std::isfinite(out[i].x));
    CHECK(std::fabs(out[i].x - ref.x) <= 1e-6f);
    CHECK(std::fabs(out[i].y - ref.y) <= 1e-6f);
    CHECK(std::fabs(out[i].z - ref.z) <= 1e-6f);
    exact += out[i].x == ref.x && out[i].y == ref.y && out[i].z == ref.z;
    minified += q.w > 0.0f;
  }
  CHECK(minified > queries.size() / 2);
  if (cl.device().type & CL_DEVICE_TYPE_CPU) CHECK(exact == queries.size());
}
