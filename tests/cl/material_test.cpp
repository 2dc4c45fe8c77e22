// Device material evaluation (kernels/lib/material.cl) against the host reference.
#include <catch2/catch.hpp>

#include <random>

#include "host/cl/program.h"
#include "host/device/flatten.h"
#include "host/scene/material.h"
#include "host/scene/texture.h"
#include "tests/support/cl_fixture.h"

using namespace zrak;

TEST_CASE("device material parameters equal the host reference, constant and textured, at any level of detail", "[cl]") {
  ClContext& cl = test_cl_context();
  std::mt19937 rng(43);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f), wide(-2.0f, 2.0f);

  std::vector<Texture> textures;
  for (const int channels : {1, 3}) {
    Texture t;
    t.width = 7;
    t.height = 5;
    t.channels = channels;
    t.wrap = channels == 1 ? TextureWrap::kMirror : TextureWrap::kRepeat;
    t.texels.resize(size_t(t.width) * t.height * channels);
    for (float& v : t.texels) v = u01(rng);
    build_mip_levels(t);
    textures.push_back(t);
  }
  // Each parameter a constant, or textured by the grey or the RGB texture, scaled and moved.
  auto param = [&](bool rgb) {
    MaterialParam p;
    p.constant = rgb ? Vec3(u01(rng), u01(rng), u01(rng)) : Vec3(4.0f * u01(rng));
    const int pick = static_cast<int>(u01(rng) * 3.0f);
    p.texture = pick == 0 ? -1 : pick - 1;
    p.uv_scale = {wide(rng), wide(rng)};
    p.uv_offset = {wide(rng), wide(rng)};
    p.uv_rotation = u01(rng) < 0.5f ? 0.0f : 4.0f * wide(rng);  // KHR_texture_transform's
    return p;
  };
  std::vector<Material> materials(40);
  for (Material& m : materials) {
    m.color = param(true), m.kd = param(false), m.ks = param(false), m.shininess = param(false);
    m.kr = param(false), m.gloss = param(false), m.kt = param(false), m.ior = param(false);
    m.absorption = param(true);
  }

  std::vector<zk_f4> queries;
  for (uint32_t m = 0; m < materials.size(); ++m)
    for (int i = 0; i < 100; ++i)  // a cone level of detail in .w: level 0 (-inf), magnified, minified
      queries.push_back({ZK_AS_FLOAT(m), wide(rng), wide(rng), i % 4 == 0 ? kTextureLevelZero : 6.0f * wide(rng)});

  const DevTextureSet set = flatten_textures(textures);
  ClBuffer<zk_f4> q(cl, queries.size()), out(cl, 4 * queries.size());
  ClBuffer<DevMaterial> mats;
  ClBuffer<DevTexture> texs;
  ClBuffer<float> texels;
  q.upload(cl, queries);
  mats.upload(cl, flatten_materials(materials));
  texs.upload(cl, set.descriptors);
  texels.upload(cl, set.texels);
  Kernel k(cl.program(), "evaluate_materials");
  const zk_u32 count = static_cast<zk_u32>(queries.size());
  k.set_args(q, out, count, mats, texs, texels);
  k.run(cl, count);
  const std::vector<zk_f4> r = out.download(cl);

  size_t differ = 0, textured = 0;
  for (size_t i = 0; i < queries.size(); ++i) {
    const Material& m = materials[ZK_AS_U32(queries[i].x)];
    const Vec2 uv(queries[i].y, queries[i].z);
    const float lod = queries[i].w;
    const Vec3 color = evaluate_rgb(m.color, textures, uv, lod), absorption = evaluate_rgb(m.absorption, textures, uv, lod);
    const float host[13] = {color.x, color.y, color.z, evaluate_scalar(m.kd, textures, uv, lod),
                            evaluate_scalar(m.ks, textures, uv, lod), evaluate_scalar(m.shininess, textures, uv, lod),
                            evaluate_scalar(m.kr, textures, uv, lod), evaluate_scalar(m.gloss, textures, uv, lod),
                            evaluate_scalar(m.kt, textures, uv, lod), evaluate_scalar(m.ior, textures, uv, lod),
                            absorption.x, absorption.y, absorption.z};
    const zk_f4 a = r[3 * i], b = r[3 * i + 1], c = r[3 * i + 2], d = r[3 * count + i];
    const float device[13] = {a.x, a.y, a.z, a.w, b.x, b.y, b.z, b.w, c.x, c.y, d.x, d.y, d.z};
    textured += m.color.texture >= 0;
    for (int p = 0; p < 13; ++p) {
      CAPTURE(i, p, host[p], device[p]);
      CHECK(std::fabs(device[p] - host[p]) <= 1e-5f * std::max(1.0f, std::fabs(host[p])));
      differ += device[p] != host[p];
    }
  }
  CHECK(textured > queries.size() / 3);
  if (cl.device().type & CL_DEVICE_TYPE_CPU) CHECK(differ == 0);  // bit for bit on PoCL
}
