/* shade_surface — the shading model (docs/architecture.md, "Shading model") at each path
 * ray's closest hit.
 * Reads:  rays, hits, paths [first, end) (a chunk of the path queue); the scene's shading
 *         data (every sub-scene's positions, normals, uvs, tangents and vertex indices of triangles;
 *         spheres; a material per primitive), the instances, materials, textures, lights,
 *         the frame.
 * Writes: the ambient term and emission (and the background for misses) straight into pixel sums; one
 *         shadow ray per point light and S per area light into the shadow queue (slots from
 *         atomic counters, per ray or per work-group: ZK_GROUP_QUEUE_SLOTS below), each
 *         carrying what it adds if nothing blocks it.
 *         Below the maximum depth, the mirror ray (or G glossy rays in the cone of half-angle g,
 *         at the camera ray's hit) and the refracted ray (total internal reflection sends its
 *         weight along the mirror ray) into the next path queue, with their weights and ray
 *         cones (texture level of detail: docs/architecture.md, "Texture level of detail").
 * Next stage: intersect_any on the shadow queue, then accumulate; then intersect_closest on
 * the next path queue. */

/* The light's contribution through one sample point, or 0 when it cannot light the point. */
inline float3 zk_phong(float3 n, float3 v, float3 l, float3 e, float3 kd_c, float ks, float shininess) {
  const float ndl = dot(n, l);
  if (!(ndl > 0.0f)) return (float3)(0.0f);
  const float3 r = 2.0f * ndl * n - l; /* reflect(-L, N) */
  const float rdv = dot(r, v);
  /* rdv^shininess as exp2(shininess · log2 rdv): PoCL's pow works in extended precision and
   * cost this kernel 15 % of its instructions (callgrind, the terrain demo); the error here
   * is a few ulp times the shininess, far below a pixel's 8 bits. */
  const float spec = ks > 0.0f && rdv > 0.0f ? ks * exp2(shininess * log2(rdv)) : 0.0f;
  return e * (kd_c * ndl + (float3)(spec)); /* specular in the light's colour */
}

/* What a ray that hits nothing sees: the background, or with a sky (frame.sky_zenith.w = 1)
 * a gradient in the height h = D̂ · up of its direction: linear from the background (the
 * horizon, h = 0) to sky_zenith (h = 1), and below the horizon down to half the background
 * (h = −1), a ground that is darker than the sky. */
inline float3 zk_sky(DevFrame frame, float3 d) {
  if (!(frame.sky_zenith.w > 0.0f)) return frame.background.xyz;
  const float h = clamp(dot(normalize(d), frame.sky_up.xyz), -1.0f, 1.0f);
  return h >= 0.0f ? mix(frame.background.xyz, frame.sky_zenith.xyz, h) : frame.background.xyz * (1.0f + 0.5f * h);
}

/* Queue slots (docs/architecture.md, "The GPU path"): on the GPU path (ZK_PACKET_WIDTH 1)
 * a work-group takes one slot range per queue with one atomic add, each item its part by a
 * prefix sum in local memory; elsewhere every ray takes its slot with an atomic add of its own
 * (PoCL runs a work-group's items in one loop on one core, where one uncontended atomic is
 * cheaper than the second pass the group needs to count first). The image is the same either
 * way: a queue's order decides nothing but the speed. */
#ifndef ZK_GROUP_QUEUE_SLOTS
#define ZK_GROUP_QUEUE_SLOTS (ZK_PACKET_WIDTH == 1)
#endif

/* Where a ray's slots come from: `counter` (an atomic add per ray) when it is not 0, else
 * consecutive slots from `base` that the work-group's scan handed out. With `emit` 0 the
 * rays are only counted, not written. */
typedef struct ZkSlots {
  __global uint* counter;
  uint base, used;
  int emit;
} ZkSlots;

inline uint zk_take_slots(ZkSlots* s, uint n) {
  const uint slot = s->counter != 0 ? atomic_add(s->counter, n) : s->base + s->used;
  s->used += n;
  return slot;
}

/* What shading a hit needs beyond the hit itself. */
typedef struct ZkShadePoint {
  float3 p, ng, ns, v, d, weight, kd_c;
  float2 uv;
  float ks, shininess;
  float lod;        /* the ray cone's level of detail here, before a texture's size (zk_cone_lod) */
  float cone_width; /* the cone's width here */
  float curvature;  /* signed: 1/r on a sphere seen from outside, -1/r from inside; 0 on triangles */
  int entering;
  uint material;
  DevPathState path;
} ZkShadePoint;

/* The shadow rays of one shading point: one per point light and `samples` per area light, in
 * a fixed order; a sample that cannot light the point (behind a one-sided light, or nothing
 * to add) sends none. */
inline void zk_shadow_rays(const ZkShadePoint* sp, DevFrame frame, __global const DevLight* lights, ZkSlots* slots,
                           __global DevRay* shadow_rays, __global DevShadowInfo* shadow_info) {
  /* Shadow rays leave from just above the surface, on the side the ray came from. */
  const float3 origin = sp->p + frame.ray_epsilon * sp->ng;
  for (uint l = 0; l < frame.light_count; ++l) {
    const DevLight light = lights[l];
    const uint kind = as_uint(light.position.w);
    const uint samples = zk_light_shadow_rays(light, frame.area_samples);
    /* The side a rectangle (edge_u × edge_v) or a disk (its normal) lights; a disk's plane. */
    const float3 facing = kind == ZK_LIGHT_DISK ? light.edge_u.xyz : cross(light.edge_u.xyz, light.edge_v.xyz);
    const float radius = light.edge_u.w;
    const float3 helper = fabs(facing.x) > 0.5f ? (float3)(0.0f, 1.0f, 0.0f) : (float3)(1.0f, 0.0f, 0.0f);
    const float3 disk_u = kind == ZK_LIGHT_DISK ? normalize(cross(facing, helper)) : (float3)(0.0f);
    const float3 disk_v = cross(facing, disk_u);
    for (uint s = 0; s < samples; ++s) {
      float3 target = light.position.xyz;
      if (kind != ZK_LIGHT_POINT) {
        const uint purpose = ZK_RNG_LIGHT + 2u * (l * 4096u + s);
        const float a = zk_random(frame.seed, sp->path.pixel, sp->path.sample, sp->path.address, purpose);
        const float b = zk_random(frame.seed, sp->path.pixel, sp->path.sample, sp->path.address, purpose + 1u);
        if (kind == ZK_LIGHT_RECTANGLE) {
          target += (a - 0.5f) * light.edge_u.xyz + (b - 0.5f) * light.edge_v.xyz;
        } else if (kind == ZK_LIGHT_SPHERE) { /* uniform on the sphere's surface */
          const float z = 1.0f - 2.0f * a, r = sqrt(max(0.0f, 1.0f - z * z)), phi = 6.28318530718f * b;
          target += radius * (float3)(r * cos(phi), r * sin(phi), z);
        } else { /* uniform on the disk */
          const float r = radius * sqrt(a), phi = 6.28318530718f * b;
          target += r * cos(phi) * disk_u + r * sin(phi) * disk_v;
        }
        if (kind != ZK_LIGHT_SPHERE && !(dot(facing, origin - target) > 0.0f)) continue;
      }
      const float3 to_light = target - origin;
      const float3 c = sp->weight *
                       zk_phong(sp->ns, sp->v, normalize(to_light), light.color.xyz, sp->kd_c, sp->ks, sp->shininess) /
                       (float)samples;
      if (!(c.x > 0.0f || c.y > 0.0f || c.z > 0.0f)) continue;
      const uint slot = zk_take_slots(slots, 1u);
      if (!slots->emit) continue;
      DevRay sr;
      sr.org_tmin = (float4)(origin, 0.0f);
      sr.dir_tmax = (float4)(to_light, 1.0f - 1e-4f); /* up to, not onto, the light */
      shadow_rays[slot] = sr;
      DevShadowInfo info;
      info.contribution = (float4)(c, as_float(sp->path.pixel));
      shadow_info[slot] = info;
    }
  }
}

/* The reflected (or G glossy) and refracted rays of one shading point, below the maximum depth. */
inline void zk_next_rays(const ZkShadePoint* sp, DevFrame frame, __global const DevMaterial* m,
                         __global const DevTexture* textures, __global const float* texels, ZkSlots* slots,
                         __global DevRay* next_rays, __global DevPathState* next_paths) {
  const DevPathState path = sp->path;
  if (path.depth >= frame.max_depth) return;
  const float2 uv = sp->uv;
  const float lod = sp->lod;
  const float kr = zk_material_scalar(m->kr, textures, texels, uv, lod);
  const float kt = zk_material_scalar(m->kt, textures, texels, uv, lod);
  if (!(kr > 0.0f) && !(kt > 0.0f)) return;
  const float3 ns = sp->ns, ng = sp->ng, p = sp->p;
  const float3 dn = normalize(sp->d);
  const float cosi = -dot(dn, ns);
  float3 reflect_weight = sp->weight * kr;
  float3 refract_weight = sp->weight * kt;
  float3 refracted = (float3)(0.0f);
  /* The ray cones on (Ray Tracing Gems 2019, ch. 20): the width carries on from the hit; a
   * mirror adds twice the surface's spread over the footprint (curved: 2 · curvature · width);
   * a refraction scales the spread by eta (Snell for small angles, across the plane of
   * incidence) and bends it by the surface's power, (1 - eta) · curvature · width. Flat
   * triangles have no curvature (smooth normals included). */
  const float width = sp->cone_width, spread = path.absorption.w;
  const float reflect_spread = spread + 2.0f * sp->curvature * width;
  float refract_spread = spread;
  if (kt > 0.0f) {
    const float ior = zk_material_scalar(m->ior, textures, texels, uv, lod);
    const float eta = sp->entering ? 1.0f / ior : ior;
    refract_spread = eta * spread - (1.0f - eta) * sp->curvature * width;
    const float k = 1.0f - eta * eta * (1.0f - cosi * cosi);
    if (k < 0.0f) { /* total internal reflection */
      reflect_weight += refract_weight;
      refract_weight = (float3)(0.0f);
    } else {
      refracted = eta * dn + (eta * cosi - sqrt(k)) * ns;
    }
  }
  const float3 mirror = dn + 2.0f * cosi * ns;
  if (max(reflect_weight.x, max(reflect_weight.y, reflect_weight.z)) >= frame.min_weight) {
    const float gloss = zk_material_scalar(m->gloss, textures, texels, uv, lod);
    const uint rays_out = gloss > 0.0f && path.depth == 0u ? max(1u, frame.glossy_samples) : 1u;
    const uint slot0 = zk_take_slots(slots, rays_out);
    if (slots->emit) {
      const float3 w = reflect_weight / (float)rays_out;
      /* An orthonormal frame around the mirror direction, for the glossy cone. */
      float3 t1 = (float3)(0.0f), t2 = (float3)(0.0f);
      float cos_max = 1.0f;
      if (rays_out > 1u) {
        const float3 helper = fabs(mirror.x) > 0.5f ? (float3)(0.0f, 1.0f, 0.0f) : (float3)(1.0f, 0.0f, 0.0f);
        t1 = normalize(cross(mirror, helper));
        t2 = cross(mirror, t1);
        cos_max = cos(gloss);
      }
      for (uint g = 0; g < rays_out; ++g) {
        float3 dir = mirror;
        uint branch = 1u;
        if (rays_out > 1u) { /* uniform in the cone's solid angle */
          const float a = zk_random(frame.seed, path.pixel, path.sample, path.address, ZK_RNG_GLOSSY + 2u * g);
          const float b = zk_random(frame.seed, path.pixel, path.sample, path.address, ZK_RNG_GLOSSY + 2u * g + 1u);
          const float cz = 1.0f - a * (1.0f - cos_max), sz = sqrt(max(0.0f, 1.0f - cz * cz));
          const float phi = 6.28318530718f * b;
          dir = cz * mirror + sz * (cos(phi) * t1 + sin(phi) * t2);
          if (dot(dir, ng) < 0.0f) dir -= 2.0f * dot(dir, ng) * ng; /* not into the surface */
          branch = 3u + g;
        }
        DevRay nr;
        nr.org_tmin = (float4)(p + frame.ray_epsilon * ng, 0.0f);
        nr.dir_tmax = (float4)(dir, INFINITY);
        DevPathState np = path;
        np.weight = (float4)(w, width);
        np.absorption.w = reflect_spread;
        np.depth = path.depth + 1u;
        np.address = zk_child_address(path.address, branch);
        next_rays[slot0 + g] = nr;
        next_paths[slot0 + g] = np; /* the medium stays: a reflection stays on its side */
      }
    }
  }
  if (max(refract_weight.x, max(refract_weight.y, refract_weight.z)) >= frame.min_weight) {
    const uint slot = zk_take_slots(slots, 1u);
    if (!slots->emit) return;
    DevRay nr;
    nr.org_tmin = (float4)(p - frame.ray_epsilon * ng, 0.0f); /* the other side */
    nr.dir_tmax = (float4)(refracted, INFINITY);
    DevPathState np = path;
    np.weight = (float4)(refract_weight, width);
    np.absorption = (float4)(sp->entering ? zk_material_rgb(m->absorption, textures, texels, uv, lod) : (float3)(0.0f),
                             refract_spread);
    np.depth = path.depth + 1u;
    np.address = zk_child_address(path.address, 2u);
    next_rays[slot] = nr;
    next_paths[slot] = np;
  }
}

/* The work-group's slot ranges in the shadow and next queues: each item's exclusive prefix of
 * `mine` (shadow, next) in the group, plus the base that one atomic add per queue took for
 * the whole group. Every item of the group must call it (barriers). `scan`: 2 · size + 1
 * entries of local memory (Hillis–Steele, ping-ponging between its halves; the last entry
 * passes the bases on). */
inline uint2 zk_group_slots(uint2 mine, __local uint2* scan, __global DevQueueCounters* counters) {
  const uint lid = get_local_id(0), n = get_local_size(0);
  uint in = 0u, out = n;
  scan[lid] = mine;
  barrier(CLK_LOCAL_MEM_FENCE);
  for (uint offset = 1u; offset < n; offset <<= 1) {
    uint2 v = scan[in + lid];
    if (lid >= offset) v += scan[in + lid - offset];
    scan[out + lid] = v;
    barrier(CLK_LOCAL_MEM_FENCE);
    const uint t = in;
    in = out;
    out = t;
  }
  const uint2 inclusive = scan[in + lid];
  if (lid == n - 1u) {
    uint2 base = (uint2)(0u);
    if (inclusive.x > 0u) base.x = atomic_add(&counters->shadow_rays, inclusive.x);
    if (inclusive.y > 0u) base.y = atomic_add(&counters->next_rays, inclusive.y);
    scan[2u * n] = base;
  }
  barrier(CLK_LOCAL_MEM_FENCE);
  return scan[2u * n] + inclusive - mine;
}

__kernel void shade_surface(uint first, uint end, __global const DevRay* rays, __global const DevHit* hits,
                            __global const DevPathState* paths, DevFrame frame,
                            __global const float4* positions, __global const float4* normals,
                            __global const float2* uvs, __global const float4* tangents,
                            __global const uint4* triangles,
                            __global const float4* spheres, __global const uint* prim_material,
                            __global const DevInstance* instances,
                            __global const DevMaterial* materials, __global const DevTexture* textures,
                            __global const float* texels, __global const DevLight* lights,
                            __global DevRay* shadow_rays, __global DevShadowInfo* shadow_info,
                            __global long* sums, __global DevRay* next_rays, __global DevPathState* next_paths,
                            __global DevQueueCounters* counters, __local uint2* scan) {
  const uint i = first + get_global_id(0);
  int shaded = 0; /* a hit to light and send rays on from */
  ZkShadePoint sp;
  if (i < end) {
    const DevHit hit = hits[i];
    const DevPathState path = paths[i];
    const DevRay ray = rays[i];
    /* Inside a medium the weight falls by exp(-σ·d) over the distance d travelled, in each
     * channel whose σ is not 0 (a ray leaving an open mesh runs to d = ∞, where σ = 0 would
     * make 0·∞ a NaN: that channel keeps its weight, the others fall to 0). */
    float3 weight = path.weight.xyz;
    if (any(path.absorption.xyz > 0.0f)) {
      const float3 sigma = path.absorption.xyz;
      weight *= select((float3)(1.0f), exp(-sigma * (hit.t * length(ray.dir_tmax.xyz))), isgreater(sigma, (float3)(0.0f)));
    }
    if (hit.id == ZK_MISS) {
      zk_add_to_pixel(sums, path.pixel, weight * zk_sky(frame, ray.dir_tmax.xyz));
    } else {
      shaded = 1;
      const float3 d = ray.dir_tmax.xyz;
      const float3 p = ray.org_tmin.xyz + hit.t * d;
      /* The ray cone's width here: its width at the origin grown by its spread over the distance. */
      const float cone_width = path.weight.w + path.absorption.w * (hit.t * length(d));

      /* The instance hit and the primitive in its sub-scene (DevInstance). Normals go from the
       * sub-scene's space to the world by the inverse transpose, each vertex's normalised before
       * they are interpolated (as baking static geometry does). Geometric and shading normal are
       * then turned to face the incoming ray; texture coordinates interpolated. */
      __global const DevInstance* inst = instances + zk_find_instance(instances, frame.instance_count, hit.id);
      const uint prim = hit.id - inst->id_base;
      sp.material = inst->material != ZK_NO_MATERIAL ? inst->material : prim_material[inst->prim_base + prim];
      __global const DevMaterial* m = materials + sp.material; /* read fields, not 640 bytes */
      float3 ng, ns;
      float2 uv = (float2)(0.0f);
      /* |det| of the instance's world → object map: areas in the world are object areas over it. */
      const float det = fabs(dot(inst->object_from_world[0].xyz, cross(inst->object_from_world[1].xyz, inst->object_from_world[2].xyz)));
      float world_area = 1.0f, curvature = 0.0f;
      float lod = -INFINITY; /* a sphere's: its uvs are all 0 (uv area 0: level 0) */
      float2 uv0 = (float2)(0.0f), uv1 = (float2)(0.0f), uv2 = (float2)(0.0f);
      if (prim < inst->tri_count) {
        const uint4 tri = triangles[inst->tri_base + prim];
        const float3 p0 = positions[tri.x].xyz, p1 = positions[tri.y].xyz, p2 = positions[tri.z].xyz;
        ng = zk_normal_to_world(inst, cross(p1 - p0, p2 - p0));
        /* The inverse transpose keeps it outward under a mirroring transform too (baking swaps
         * two vertices to the same end). */
        const float w0 = 1.0f - hit.u - hit.v;
        ns = w0 * zk_world_vertex_normal(inst, normals[tri.x].xyz) + hit.u * zk_world_vertex_normal(inst, normals[tri.y].xyz) +
             hit.v * zk_world_vertex_normal(inst, normals[tri.z].xyz);
        if (!(dot(ns, ns) > 0.0f)) ns = ng;
        uv0 = uvs[tri.x], uv1 = uvs[tri.y], uv2 = uvs[tri.z];
        uv = w0 * uv0 + hit.u * uv1 + hit.v * uv2;
        world_area = length(ng) / det; /* the cofactor map: det(M) M^-T (p1 - p0) × (p2 - p0) */
        lod = zk_cone_lod(uv0, uv1, uv2, world_area, cone_width, dot(normalize(ng), d) / length(d));
        /* A normal map (glTF's normalTexture) tilts the shading normal in the tangent frame of the
         * sub-scene's space, before it goes to the world: n' = x·t + y·b + z·n with (x, y, z) =
         * (2·texel - 1) · (scale, scale, 1), t made normal to n, b = w · (n × t). Vertices without
         * a tangent (0) leave the normal as it is. The host never sets a normal map without a
         * tangent buffer (host/render/renderer.cpp). */
        if (m->normal_map.texture != ZK_NO_TEXTURE) {
          const float4 t0 = tangents[tri.x], t1 = tangents[tri.y], t2 = tangents[tri.z];
          float3 t = w0 * t0.xyz + hit.u * t1.xyz + hit.v * t2.xyz;
          float3 n = w0 * normals[tri.x].xyz + hit.u * normals[tri.y].xyz + hit.v * normals[tri.z].xyz;
          if (dot(n, n) > 0.0f) {
            n = normalize(n);
            t -= dot(t, n) * n;
            if (dot(t, t) > 1e-12f) {
              t = normalize(t);
              const float3 b = (w0 * t0.w + hit.u * t1.w + hit.v * t2.w < 0.0f ? -1.0f : 1.0f) * cross(n, t);
              /* At the hit's level of detail: a minified map must not sparkle. */
              float3 c = 2.0f * zk_material_sample(m->normal_map, textures, texels, uv, lod) - 1.0f;
              c.x *= m->normal_map.value.x;
              c.y *= m->normal_map.value.x;
              const float3 mapped = c.x * t + c.y * b + c.z * n;
              if (dot(mapped, mapped) > 0.0f) ns = zk_normal_to_world(inst, mapped);
            }
          }
        }
      } else {
        const float4 sphere = spheres[inst->sphere_base + prim - inst->tri_count];
        ng = zk_normal_to_world(inst, zk_to_object_point(inst, p) - sphere.xyz);
        ns = ng;
        curvature = cbrt(det) / sphere.w; /* a scaled instance: its mean scale */
      }
      ng = normalize(ng);
      ns = normalize(ns);
      sp.entering = dot(ng, d) < 0.0f; /* from the side the geometric normal points to */
      sp.lod = lod;
      sp.cone_width = cone_width;
      sp.curvature = sp.entering ? curvature : -curvature;
      if (dot(ng, d) > 0.0f) ng = -ng;
      if (dot(ns, d) > 0.0f) ns = -ns;
      sp.p = p, sp.ng = ng, sp.ns = ns, sp.d = d, sp.v = -normalize(d), sp.uv = uv;
      sp.weight = weight, sp.path = path;

      sp.kd_c = zk_material_scalar(m->kd, textures, texels, uv, lod) * zk_material_rgb(m->color, textures, texels, uv, lod);
      sp.ks = zk_material_scalar(m->ks, textures, texels, uv, lod);
      sp.shininess = zk_material_scalar(m->shininess, textures, texels, uv, lod);
      /* Ambient, scaled by the material's occlusion, and the light the surface gives off itself. */
      const float occlusion = zk_material_scalar(m->occlusion, textures, texels, uv, lod);
      const float3 emission = zk_material_rgb(m->emission, textures, texels, uv, lod);
      zk_add_to_pixel(sums, path.pixel, weight * (frame.ambient.xyz * sp.kd_c * occlusion + emission));
    }
  }
  __global const DevMaterial* m = materials + (shaded ? sp.material : 0u);
  ZkSlots shadow_slots = {0, 0u, 0u, 1}, next_slots = {0, 0u, 0u, 1};
#if ZK_GROUP_QUEUE_SLOTS
  /* Count first (the same code, writing nothing), then take the group's slots, then write. */
  ZkSlots count_shadow = {0, 0u, 0u, 0}, count_next = {0, 0u, 0u, 0};
  if (shaded) {
    zk_shadow_rays(&sp, frame, lights, &count_shadow, shadow_rays, shadow_info);
    zk_next_rays(&sp, frame, m, textures, texels, &count_next, next_rays, next_paths);
  }
  const uint2 base = zk_group_slots((uint2)(count_shadow.used, count_next.used), scan, counters);
  shadow_slots.base = base.x;
  next_slots.base = base.y;
#else
  shadow_slots.counter = &counters->shadow_rays;
  next_slots.counter = &counters->next_rays;
#endif
  if (!shaded) return;
  zk_shadow_rays(&sp, frame, lights, &shadow_slots, shadow_rays, shadow_info);
  zk_next_rays(&sp, frame, m, textures, texels, &next_slots, next_rays, next_paths);
}
