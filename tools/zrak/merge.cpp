// `zrak merge A.zsum B.zsum … -o OUT`: slices of one render's samples (`zrak render --samples
// A:B --sums FILE`) added into its image. Integer sums add in any order, and the host resolves
// them as the resolve stage does (resolve_sums), so the image is the one-process render's,
// bit for bit. Needs no device.
#include <cstdio>
#include <set>
#include <string>
#include <vector>

#include "host/core/check.h"
#include "host/core/file_io.h"
#include "host/core/image_io.h"
#include "host/render/renderer.h"
#include "tools/zrak/commands.h"
#include "tools/zrak/zsum.h"

namespace zrak::cli {

int run_merge(const MergeOptions& o) {
  check_writable_path(o.out);
  std::vector<ZsumHeader> headers;
  for (const std::string& path : o.inputs) headers.push_back(read_zsum_header(path));
  check_zsum_slices(o.inputs, headers);  // before reading any payload: a mismatch is found at once

  const ZsumHeader& first = headers.front();
  std::vector<uint64_t> total(first.pixels() * first.channels, 0);
  std::vector<int64_t> sums;
  std::set<std::string> devices;
  for (const std::string& path : o.inputs) {
    const ZsumHeader h = read_zsum(path, &sums);
    // Unsigned addition wraps as the devices' 64-bit atomics do.
    for (size_t i = 0; i < total.size(); ++i) total[i] += static_cast<uint64_t>(sums[i]);
    devices.insert(h.device);
  }
  sums.assign(total.size(), 0);
  for (size_t i = 0; i < total.size(); ++i) sums[i] = static_cast<int64_t>(total[i]);
  const std::vector<float> rgb = resolve_sums(sums, first.total_samples);
  write_image(o.out, static_cast<int>(first.width), static_cast<int>(first.height), rgb);
  std::printf("zrak merge: %zu slice%s, %ux%u, %u samples per pixel, seed %u → %s\n", o.inputs.size(),
              o.inputs.size() == 1 ? "" : "s", first.width, first.height, first.total_samples, first.seed,
              o.out.c_str());
  if (devices.size() > 1) {
    std::string names;
    for (const std::string& d : devices) names += (names.empty() ? "" : ", ") + d;
    std::printf("  note: the slices come from %zu kinds of device (%s); the image is a one-device render's bit for "
                "bit only on devices of one kind\n",
                devices.size(), names.c_str());
  }
  return 0;
}

}  // namespace zrak::cli
