/* Small vector helpers. OpenCL cannot index a vector's components with a variable;
 * these pick one by axis (0 x, 1 y, 2 z). */

inline float zk_axis(float3 v, uint axis) { return axis == 0 ? v.x : (axis == 1 ? v.y : v.z); }
