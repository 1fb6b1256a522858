// Native counterpart of the wasm module for benchmarks and cross-checks: the
// same C ABI, driven from the command line, printing JSON.
//
//   mocon_native bench MODEL.xml STEPS      bare mj_step throughput
//   mocon_native trace MODEL.xml STEPS      qpos and contact count per step
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "mocon.h"

namespace {

int usage() {
  std::fprintf(stderr, "usage: mocon_native bench|trace MODEL.xml STEPS\n");
  return 2;
}

bool read_file(const char* path, std::string* out) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream ss;
  ss << in.rdbuf();
  *out = ss.str();
  return true;
}

int bench(mc_sim* sim, int steps) {
  mc_sim_step(sim, 100);  // warm caches and the solver's warm start
  mc_sim_reset(sim);
  const auto t0 = std::chrono::steady_clock::now();
  int resets = 0;
  for (int done = 0; done < steps; done += 1000) {
    if (mc_sim_step(sim, 1000) != 0) resets++;
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("{\"steps\":%d,\"seconds\":%.6f,\"steps_per_second\":%.1f,\"unstable\":%d}\n",
              steps, s, steps / s, resets);
  return 0;
}

int trace(mc_sim* sim, int steps) {
  int dims[MC_DIMS_COUNT];
  mc_sim_dims(sim, dims);
  std::vector<double> state(dims[MC_DIM_STATE]);
  std::printf("{\"nq\":%d,\"steps\":[\n", dims[MC_DIM_NQ]);
  for (int i = 0; i < steps; i++) {
    if (mc_sim_step(sim, 1) != 0) {
      std::fprintf(stderr, "%s\n", mc_last_error());
      return 1;
    }
    mc_sim_get_state(sim, state.data());
    std::printf("{\"ncon\":%d,\"qpos\":[", mc_sim_ncon(sim));
    for (int j = 0; j < dims[MC_DIM_NQ]; j++) {
      std::printf("%s%.17g", j ? "," : "", state[1 + j]);
    }
    std::printf("]}%s\n", i + 1 < steps ? "," : "");
  }
  std::printf("]}\n");
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) return usage();
  std::string xml;
  if (!read_file(argv[2], &xml)) {
    std::fprintf(stderr, "cannot read %s\n", argv[2]);
    return 1;
  }
  const int steps = std::atoi(argv[3]);
  mc_sim* sim = mc_sim_from_xml(xml.c_str());
  if (!sim) {
    std::fprintf(stderr, "%s: %s\n", argv[2], mc_last_error());
    return 1;
  }
  int rc = std::strcmp(argv[1], "bench") == 0   ? bench(sim, steps)
           : std::strcmp(argv[1], "trace") == 0 ? trace(sim, steps)
                                                 : usage();
  mc_sim_free(sim);
  return rc;
}
