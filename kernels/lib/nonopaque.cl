/* Surfaces a ray may pass (docs/architecture.md, "Shadows through glass, cut-outs"): an
 * alpha-MASK cut-out (alpha < cutoff) is no surface for any ray; a transmitting surface
 * (kt > 0) lets a filtered shadow ray through, times kt and the absorption inside its medium.
 * Rays go on past such a hit by tracing again from just beyond it: the closest hit of
 * [nextafter(t), tmax]. Hits come so in order of t, none twice (the same primitive gives the
 * same t for the same ray), and none nearer is skipped; surfaces at exactly the t of one
 * passed count as that one crossing. The shading data read here is shade_surface's, and so
 * is every expression (the hit's instance, material, texture coordinates, geometric normal). */

#define ZK_SURFACE_ARGS                                                                                     \
  __global const float4 *positions, __global const float2 *uvs, __global const uint4 *triangles,          \
      __global const float4 *spheres, __global const uint *prim_material, __global const DevMaterial *materials, \
      __global const DevTexture *textures, __global const float *texels, uint instance_count
#define ZK_SURFACE_PASS positions, uvs, triangles, spheres, prim_material, materials, textures, texels, instance_count

/* What a ray meets at a hit. */
typedef struct ZkCrossing {
  int present;  /* 0: a cut-out (alpha below the cutoff): no surface here */
  float kt;     /* transmission weight (0: opaque) */
  float3 sigma; /* the material's absorption σ (the medium behind the surface when entering) */
  int entering; /* from the side the geometric normal points to */
} ZkCrossing;

/* `transmission` 0: only `present` is computed (kt = 0). */
inline ZkCrossing zk_crossing(ZK_SURFACE_ARGS, __global const DevInstance* instances, DevHit hit, float3 org,
                              float3 dir, int transmission) {
  ZkCrossing c;
  c.present = 1, c.kt = 0.0f, c.sigma = (float3)(0.0f), c.entering = 1;
  __global const DevInstance* inst = instances + zk_find_instance(instances, instance_count, hit.id);
  const uint prim = hit.id - inst->id_base;
  const uint material = inst->material != ZK_NO_MATERIAL ? inst->material : prim_material[inst->prim_base + prim];
  __global const DevMaterial* m = materials + material;
  const int mask = m->alpha_mode == ZK_ALPHA_MASK;
  const int transmits = transmission && m->kt.value.x > 0.0f;
  if (!mask && !transmits) return c;
  const int is_triangle = prim < inst->tri_count;
  uint4 tri = (uint4)(0u);
  float2 uv = (float2)(0.0f);
  if (is_triangle) {
    tri = triangles[inst->tri_base + prim];
    const float w0 = 1.0f - hit.u - hit.v;
    uv = w0 * uvs[tri.x] + hit.u * uvs[tri.y] + hit.v * uvs[tri.z];
  }
  if (mask && zk_material_scalar(m->alpha, textures, texels, uv, -INFINITY) < m->alpha_cutoff) {
    c.present = 0;
    return c;
  }
  if (!transmits) return c;
  c.kt = zk_material_scalar(m->kt, textures, texels, uv, -INFINITY);
  c.sigma = zk_material_rgb(m->absorption, textures, texels, uv, -INFINITY);
  float3 ng;
  if (is_triangle) {
    const float3 p0 = positions[tri.x].xyz, p1 = positions[tri.y].xyz, p2 = positions[tri.z].xyz;
    ng = zk_normal_to_world(inst, cross(p1 - p0, p2 - p0));
  } else {
    const float3 centre = spheres[inst->sphere_base + prim - inst->tri_count].xyz;
    ng = zk_normal_to_world(inst, zk_to_object_point(inst, org + hit.t * dir) - centre);
  }
  c.entering = dot(normalize(ng), dir) < 0.0f;
  return c;
}

/* Whether hit h of a ray is no hit (a cut-out): then *ray's tmin moves past it and 1 is
 * returned, or, when nothing of the ray is left past it, h becomes a miss and 0 is returned. */
inline int zk_pass_cut_out(ZK_SURFACE_ARGS, __global const DevInstance* instances, DevRay* ray, DevHit* h) {
  if (h->id == ZK_MISS || zk_crossing(ZK_SURFACE_PASS, instances, *h, ray->org_tmin.xyz, ray->dir_tmax.xyz, 0).present)
    return 0;
  ray->org_tmin.w = nextafter(h->t, INFINITY);
  if (ray->org_tmin.w <= ray->dir_tmax.w) return 1;
  h->t = ray->dir_tmax.w, h->id = ZK_MISS, h->u = h->v = 0.0f;
  return 0;
}

/* The ray's closest hit past its cut-outs, given `h`, its closest hit over [tmin, tmax]. */
inline DevHit zk_closest_present(ZK_SURFACE_ARGS, __global const DevTlasNode* tlas, __global const DevInstance* instances,
                                 __global const DevKdNode* nodes, __global const DevPrimitive* leaves, DevRay ray,
                                 DevHit h) {
  while (zk_pass_cut_out(ZK_SURFACE_PASS, instances, &ray, &h)) h = zk_scene_traverse(tlas, instances, nodes, leaves, ray, 0);
  return h;
}

/* exp(-σ·d) in each channel whose σ is not 0 (as shade_surface's path rays). */
inline float3 zk_absorb(float3 sigma, float d) {
  return select((float3)(1.0f), exp(-sigma * d), isgreater(sigma, (float3)(0.0f)));
}

/* A shadow ray's walk through what it passes, hit by hit in order of t (zk_transmittance). */
typedef struct ZkShadowWalk {
  float3 trans; /* the fraction of light through so far */
  float3 sigma; /* the medium the ray is in */
  float t_prev; /* where it entered that medium (or the ray's tmin) */
  int crossed;  /* 1 once it passed a surface */
} ZkShadowWalk;

/* Whether a shadow ray needs the walk, given `first`, any hit of it (the any-hit traversal's);
 * if not, *trans is the answer: 1 (no hit) or 0 (an opaque hit blocks it whatever is nearer). */
inline int zk_shadow_needs_walk(ZK_SURFACE_ARGS, __global const DevInstance* instances, DevRay ray, DevHit first,
                                int transmission, float3* trans) {
  *trans = (float3)(1.0f);
  if (first.id == ZK_MISS) return 0;
  const ZkCrossing c = zk_crossing(ZK_SURFACE_PASS, instances, first, ray.org_tmin.xyz, ray.dir_tmax.xyz, transmission);
  if (!c.present || c.kt > 0.0f) return 1;
  *trans = (float3)(0.0f);
  return 0;
}

inline ZkShadowWalk zk_walk_start(DevRay ray) {
  ZkShadowWalk w;
  w.trans = (float3)(1.0f), w.sigma = (float3)(0.0f), w.t_prev = ray.org_tmin.w, w.crossed = 0;
  return w;
}

/* The walk's step at h, the ray's closest hit past the ones before (ZK_MISS: none left): 1 to
 * go on past it (*ray's tmin moved there), 0 when w->trans is the answer. The medium at the
 * origin is the one the ray first leaves, if it leaves one before it enters one. */
inline int zk_walk_step(ZK_SURFACE_ARGS, __global const DevInstance* instances, ZkShadowWalk* w, DevRay* ray,
                        DevHit h, int transmission) {
  const float3 org = ray->org_tmin.xyz, dir = ray->dir_tmax.xyz;
  const float len = length(dir);
  if (h.id != ZK_MISS) {
    const ZkCrossing c = zk_crossing(ZK_SURFACE_PASS, instances, h, org, dir, transmission);
    if (c.present) {
      if (!(c.kt > 0.0f)) {
        w->trans = (float3)(0.0f);
        return 0;
      }
      if (!w->crossed && !c.entering) w->sigma = c.sigma;
      w->crossed = 1;
      w->trans *= zk_absorb(w->sigma, (h.t - w->t_prev) * len) * c.kt;
      w->sigma = c.entering ? c.sigma : (float3)(0.0f);
      w->t_prev = h.t;
      if (!(w->trans.x > 0.0f || w->trans.y > 0.0f || w->trans.z > 0.0f)) {
        w->trans = (float3)(0.0f);
        return 0;
      }
    }
    ray->org_tmin.w = nextafter(h.t, INFINITY);
    if (ray->org_tmin.w <= ray->dir_tmax.w) return 1;
  }
  w->trans *= zk_absorb(w->sigma, (ray->dir_tmax.w - w->t_prev) * len);
  return 0;
}

/* The fraction of light a shadow ray brings over [tmin, tmax], given `first`, any hit of it.
 * With `transmission` 0 every surface but a cut-out blocks it; else each transmitting surface
 * passed multiplies it by its kt, and each stretch inside a medium by exp(-σ·d), d the
 * distance from entering to leaving it. 0: blocked. (The one-ray form; intersect_filtered's
 * packets walk their lanes together, step for step the same.) */
inline float3 zk_transmittance(ZK_SURFACE_ARGS, __global const DevTlasNode* tlas, __global const DevInstance* instances,
                               __global const DevKdNode* nodes, __global const DevPrimitive* leaves, DevRay ray,
                               DevHit first, int transmission) {
  float3 trans;
  if (!zk_shadow_needs_walk(ZK_SURFACE_PASS, instances, ray, first, transmission, &trans)) return trans;
  ZkShadowWalk w = zk_walk_start(ray);
  DevHit h = zk_scene_traverse(tlas, instances, nodes, leaves, ray, 0);
  while (zk_walk_step(ZK_SURFACE_PASS, instances, &w, &ray, h, transmission))
    h = zk_scene_traverse(tlas, instances, nodes, leaves, ray, 0);
  return w.trans;
}
