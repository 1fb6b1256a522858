// Native counterpart of the wasm module for benchmarks and cross-checks: the
// same C ABI, driven from the command line, printing JSON.
//
//   mocon_native bench MODEL.xml STEPS      bare mj_step throughput
//   mocon_native trace MODEL.xml STEPS      qpos and contact count per step
//   mocon_native character-bench STEPS      control steps/s of the default character
//   mocon_native sampler-costs SEED COUNT   costs of samples 0..COUNT-1 from the
//                                           rest pose towards the rest pose, std 0.1
//                                           (the same inputs tests give the wasm build)
//   mocon_native sampler-bench COUNT        sampler throughput on that reference
//   mocon_native cmaes FUNC DIM SEED TARGET [POP]
//                                           evaluations of our CMA-ES to reach TARGET on
//                                           sphere | ellipsoid | rosenbrock (tests against pycma)
//   mocon_native character-study            standing under PD, per integration
//                                           scheme and gain scale (docs/character.md)
//   mocon_native sdf-bench MESH.bin RES MARGIN
//                                           scene SDF build time and memory (MESH.bin as
//                                           written by scripts/bench-sdf.ts)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "mocon.h"
#include "../src/cmaes.h"

namespace {

int usage() {
  std::fprintf(stderr,
               "usage: mocon_native bench|trace MODEL.xml STEPS\n"
               "       mocon_native character-bench STEPS\n"
               "       mocon_native character-study\n");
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

// Control steps per second of the default character holding its rest pose
// (stepping restarts from the rest state every 240 steps so it never lies
// on the floor, where contacts differ).
int character_bench(int steps) {
  mc_character* ch = mc_character_build(nullptr, 0, nullptr);
  mc_sim* sim = mc_sim_from_character(ch);
  int dims[MC_DIMS_COUNT];
  mc_sim_dims(sim, dims);
  std::vector<double> rest(dims[MC_DIM_STATE]);
  mc_sim_get_state(sim, rest.data());
  mc_sim_control_step(sim, 240);
  const auto t0 = std::chrono::steady_clock::now();
  for (int done = 0; done < steps; done += 240) {
    mc_sim_set_state(sim, rest.data());
    mc_sim_control_step(sim, 240);
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("{\"steps\":%d,\"seconds\":%.6f,\"steps_per_second\":%.1f}\n", steps, s, steps / s);
  mc_sim_free(sim);
  mc_character_free(ch);
  return 0;
}

struct StandResult {
  bool unstable = false;
  double fell_at = -1;      // s, first time the pelvis dropped 0.3 m
  double drift = 0;         // max |pelvis z - start|, m
};

StandResult stand(const double* options, double seconds) {
  StandResult r;
  mc_character* ch = mc_character_build(nullptr, 0, options);
  if (!ch) {
    r.unstable = true;
    return r;
  }
  mc_sim* sim = mc_sim_from_character(ch);
  int dims[MC_DIMS_COUNT];
  mc_sim_dims(sim, dims);
  std::vector<double> s(dims[MC_DIM_STATE]);
  mc_sim_get_state(sim, s.data());
  const double z0 = s[1 + 2];
  for (int i = 0; i < (int)(seconds * 240); i++) {
    if (mc_sim_control_step(sim, 1) != 0) {
      r.unstable = true;
      break;
    }
    mc_sim_get_state(sim, s.data());
    r.drift = std::max(r.drift, std::abs(s[1 + 2] - z0));
    if (r.fell_at < 0 && z0 - s[1 + 2] > 0.3) r.fell_at = s[0];
  }
  mc_sim_free(sim);
  mc_character_free(ch);
  return r;
}

int character_study() {
  std::printf("| PD integration | substeps | gain scale | rolling friction | 10 s of standing |\n|---|---:|---:|---:|---|\n");
  struct Row { int implicit; int substeps; double gain; double rolling; };
  const Row rows[] = {{0, 1, 1, 0}, {0, 2, 1, 0}, {0, 4, 1, 0}, {1, 1, 1, 0}, {1, 2, 1, 0},
                      {1, 1, 1, 0.3}, {1, 1, 1.5, 0}, {1, 1, 2, 0}, {1, 1, 2, 0.3}, {1, 2, 2, 0}};
  for (const Row& row : rows) {
    double o[MC_OPT_COUNT];
    mc_character_default_options(o);
    o[MC_OPT_IMPLICIT_DAMPING] = row.implicit;
    o[MC_OPT_SUBSTEPS] = row.substeps;
    o[MC_OPT_GAIN_SCALE] = row.gain;
    o[MC_OPT_ROLLING_FRICTION] = row.rolling;
    const StandResult r = stand(o, 10.0);
    char what[128];
    if (r.unstable) std::snprintf(what, sizeof(what), "numerically unstable (MuJoCo reset)");
    else if (r.fell_at >= 0) std::snprintf(what, sizeof(what), "falls at t = %.2f s", r.fell_at);
    else std::snprintf(what, sizeof(what), "stands, pelvis drift %.1f mm", 1000 * r.drift);
    std::printf("| %s | %d | %.1f | %.1f | %s |\n", row.implicit ? "Kd implicit (joint damping)" : "explicit",
                row.substeps, row.gain, row.rolling, what);
  }
  return 0;
}

// The default character's sampler set up on the rest frame: from the rest
// state towards the rest pose, zero velocity, offsets N(0, 0.1) on every axis.
// The same inputs the wasm tests and benchmarks give the wasm build.
struct RestFrameSampler {
  mc_character* ch = mc_character_build(nullptr, 0, nullptr);
  mc_sampler* s = mc_sampler_create(ch, 1, 20);
  RestFrameSampler() {
    mc_sim* sim = mc_sim_from_character(ch);
    int dims[MC_DIMS_COUNT];
    mc_sim_dims(sim, dims);
    std::vector<double> state(dims[MC_DIM_STATE]);
    mc_sim_get_state(sim, state.data());
    mc_sim_free(sim);
    std::vector<double> qpos(state.begin() + 1, state.begin() + 1 + dims[MC_DIM_NQ]);
    std::vector<double> qvel(dims[MC_DIM_NV], 0.0), quats(8 * 17 * 4, 0.0), mean(51, 0.0), sd(51, 0.1);
    for (size_t q = 0; q < quats.size(); q += 4) quats[q] = 1;
    mc_sampler_set_reference(s, qpos.data(), qpos.data(), qvel.data(), quats.data());
    mc_sampler_set_starts(s, 1, state.data(), mean.data(), sd.data());
  }
  ~RestFrameSampler() {
    mc_sampler_free(s);
    mc_character_free(ch);
  }
};

int sampler_costs(int seed, int count) {
  RestFrameSampler r;
  std::vector<double> costs(count);
  if (mc_sampler_run(r.s, seed, 1, 0, count, 0, costs.data(), nullptr) < 0) {
    std::fprintf(stderr, "%s\n", mc_last_error());
    return 1;
  }
  std::printf("[");
  for (int i = 0; i < count; i++) std::printf("%s%.17g", i ? "," : "", costs[i]);
  std::printf("]\n");
  return 0;
}

// Samples per second of the sampler on the rest frame, COUNT samples in one run.
int sampler_bench(int count) {
  RestFrameSampler r;
  std::vector<double> costs(count), rec(20 * mc_sampler_record_size(r.s));
  mc_sampler_run(r.s, 1, 1, 0, std::min(count, 50), 20, costs.data(), rec.data());  // warm up
  const auto t0 = std::chrono::steady_clock::now();
  mc_sampler_run(r.s, 1, 1, 0, count, 20, costs.data(), rec.data());
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("{\"samples\":%d,\"seconds\":%.6f,\"samples_per_second\":%.1f}\n", count, sec, count / sec);
  return 0;
}

double test_function(const std::string& f, const double* x, int n) {
  double s = 0;
  if (f == "sphere") {
    for (int i = 0; i < n; i++) s += x[i] * x[i];
  } else if (f == "ellipsoid") {
    for (int i = 0; i < n; i++) s += std::pow(1e6, n > 1 ? (double)i / (n - 1) : 0) * x[i] * x[i];
  } else {  // rosenbrock
    for (int i = 0; i + 1 < n; i++) s += 100 * std::pow(x[i + 1] - x[i] * x[i], 2) + std::pow(1 - x[i], 2);
  }
  return s;
}

// x0 = 1 (sphere, ellipsoid) or 0 (rosenbrock), sigma0 = 0.5, until f < target
// or 2e6 evaluations; prints the evaluations used.
int cmaes_run(const std::string& f, int n, int seed, double target, int pop) {
  if (f != "sphere" && f != "ellipsoid" && f != "rosenbrock") return usage();
  std::vector<double> x0(n, f == "rosenbrock" ? 0.0 : 1.0);
  mocon::CmaesOptions o;
  o.dim = n;
  o.population = pop;
  o.seed = (uint64_t)seed;
  mocon::Cmaes es(o, x0.data(), 0.5, nullptr, nullptr);
  std::vector<double> xs((size_t)es.population() * n), fit(es.population());
  while (es.best_fitness() >= target && es.evaluations() < 2000000) {
    es.Ask(xs.data());
    for (int k = 0; k < es.population(); k++) fit[k] = test_function(f, xs.data() + (size_t)k * n, n);
    es.Tell(fit.data());
  }
  std::printf("{\"evaluations\":%ld,\"best\":%.6g,\"population\":%d}\n", es.evaluations(), es.best_fitness(),
              es.population());
  return 0;
}

// Build time of the scene SDF for a mesh file: int32 nv, nt; nv x 3 float64;
// nt x 3 int32, little-endian (what scripts/bench-sdf.ts writes).
int sdf_bench(const char* path, int resolution, double margin) {
  std::string bytes;
  int32_t counts[2];
  if (!read_file(path, &bytes) || bytes.size() < 8) return std::fprintf(stderr, "cannot read %s\n", path), 1;
  std::memcpy(counts, bytes.data(), 8);
  if (counts[0] < 0 || counts[1] < 0 || bytes.size() != 8 + 24 * (size_t)counts[0] + 12 * (size_t)counts[1]) {
    return std::fprintf(stderr, "%s: size does not match its vertex and triangle counts\n", path), 1;
  }
  std::vector<double> v(3 * (size_t)counts[0]);
  std::vector<int> t(3 * (size_t)counts[1]);
  std::memcpy(v.data(), bytes.data() + 8, 8 * v.size());
  std::memcpy(t.data(), bytes.data() + 8 + 8 * v.size(), 4 * t.size());
  const auto t0 = std::chrono::steady_clock::now();
  mc_sdf* sdf = mc_sdf_build(v.data(), counts[0], t.data(), counts[1], resolution, margin);
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!sdf) return std::fprintf(stderr, "%s\n", mc_last_error()), 1;
  double info[MC_SDF_INFO_COUNT];
  mc_sdf_info(sdf, info);
  mc_sdf_free(sdf);
  std::printf("{\"seconds\":%.6f,\"peak_bytes\":%.0f,\"size\":[%.0f,%.0f,%.0f]}\n", sec, info[MC_SDF_PEAK_BYTES],
              info[MC_SDF_NX], info[MC_SDF_NY], info[MC_SDF_NZ]);
  return 0;
}

int main(int argc, char** argv) {
  if (argc == 5 && std::strcmp(argv[1], "sdf-bench") == 0) return sdf_bench(argv[2], std::atoi(argv[3]), std::atof(argv[4]));
  if ((argc == 6 || argc == 7) && std::strcmp(argv[1], "cmaes") == 0) {
    return cmaes_run(argv[2], std::atoi(argv[3]), std::atoi(argv[4]), std::atof(argv[5]), argc == 7 ? std::atoi(argv[6]) : 0);
  }
  if (argc == 3 && std::strcmp(argv[1], "sampler-bench") == 0) return sampler_bench(std::atoi(argv[2]));
  if (argc == 4 && std::strcmp(argv[1], "sampler-costs") == 0) return sampler_costs(std::atoi(argv[2]), std::atoi(argv[3]));
  if (argc == 3 && std::strcmp(argv[1], "character-bench") == 0) return character_bench(std::atoi(argv[2]));
  if (argc == 2 && std::strcmp(argv[1], "character-study") == 0) return character_study();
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
