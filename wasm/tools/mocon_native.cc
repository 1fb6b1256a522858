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
//   mocon_native sampler-profile FRAME.bin [--substeps N] [--iterations N] [--tolerance X]
//                                [--no-self-contacts] [--[no-]damping-in-mass] [--rounds N]
//                                           samples/s and where a sample's time goes on one
//                                           frame of real tracking (FRAME.bin as written by
//                                           scripts/bench.ts --profile), character options varied
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "mocon.h"
#include "../src/cmaes.h"
#include "../src/sampler.h"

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

// CPU time of this process, s: on a machine shared with other work the wall
// clock counts the time others had the core, this does not
double cpu_seconds() { return (double)std::clock() / CLOCKS_PER_SEC; }

int bench(mc_sim* sim, int steps) {
  mc_sim_step(sim, 100);  // warm caches and the solver's warm start
  mc_sim_reset(sim);
  const auto t0 = std::chrono::steady_clock::now();
  const double c0 = cpu_seconds();
  int resets = 0;
  for (int done = 0; done < steps; done += 1000) {
    if (mc_sim_step(sim, 1000) != 0) resets++;
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu = cpu_seconds() - c0;
  std::printf("{\"steps\":%d,\"seconds\":%.6f,\"steps_per_second\":%.1f,\"cpu_seconds\":%.6f,"
              "\"steps_per_cpu_second\":%.1f,\"unstable\":%d}\n",
              steps, s, steps / s, cpu, steps / cpu, resets);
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

// One frame of real tracking (scripts/bench.ts writes it): float64 values
//   K, count, seed, frame, gain_scale, substeps, weights[5] (the stance term off), nq, nv, state size,
//   qpos_prev[nq], qpos[nq], qvel[nv], step_quats[8 x 17 x 4], states[K x S], mean[K x 51], std[K x 51]
struct ProfileFrame {
  int k = 0, count = 0, seed = 0, frame = 0, nq = 0, nv = 0, state = 0;
  mocon::CharacterOptions options;
  mocon::CostWeights weights;
  std::vector<double> qpos_prev, qpos, qvel, quats, states, mean, sd;
};

bool read_profile_frame(const char* path, ProfileFrame* f) {
  std::string bytes;
  if (!read_file(path, &bytes) || bytes.size() % 8 != 0 || bytes.size() < 15 * 8) return false;
  std::vector<double> v(bytes.size() / 8);
  std::memcpy(v.data(), bytes.data(), bytes.size());
  f->k = (int)v[0], f->count = (int)v[1], f->seed = (int)v[2], f->frame = (int)v[3];
  f->options.gain_scale = v[4];
  f->options.substeps = (int)v[5];
  f->weights = mocon::CostWeights{v[6], v[7], v[8], v[9], v[10]};
  f->nq = (int)v[11], f->nv = (int)v[12], f->state = (int)v[13];
  size_t at = 14;
  auto take = [&](std::vector<double>* out, size_t n) {
    if (at + n > v.size()) return false;
    out->assign(v.begin() + at, v.begin() + at + n);
    at += n;
    return true;
  };
  const size_t k = f->k, dof = 3 * mocon::kMovableJoints;
  return take(&f->qpos_prev, f->nq) && take(&f->qpos, f->nq) && take(&f->qvel, f->nv) &&
         take(&f->quats, mocon::kControlStepsPerFrame * mocon::kMovableJoints * 4) && take(&f->states, k * f->state) &&
         take(&f->mean, k * dof) && take(&f->sd, k * dof) && at == v.size();
}

// Samples/s of the frame's samples (best of `rounds` runs without the
// profile), then one run with it: the phases and the contacts.
int sampler_profile(int argc, char** argv) {
  ProfileFrame f;
  if (!read_profile_frame(argv[2], &f)) return std::fprintf(stderr, "%s: not a profile frame\n", argv[2]), 1;
  int rounds = 3;
  for (int i = 3; i < argc; i++) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--substeps" && has_value) f.options.substeps = std::atoi(argv[++i]);
    else if (a == "--iterations" && has_value) f.options.solver_iterations = std::atoi(argv[++i]);
    else if (a == "--tolerance" && has_value) f.options.solver_tolerance = std::atof(argv[++i]);
    else if (a == "--rounds" && has_value) rounds = std::max(1, std::atoi(argv[++i]));
    else if (a == "--no-self-contacts") f.options.self_contacts = false;
    else if (a == "--damping-in-mass") f.options.damping_in_mass = true;
    else if (a == "--no-damping-in-mass") f.options.damping_in_mass = false;
    else return std::fprintf(stderr, "sampler-profile: unknown argument %s\n", argv[i]), 2;
  }
  std::string error;
  auto ch = mocon::build_character(mocon::neutral_skeleton(), f.options, &error);
  if (!ch) return std::fprintf(stderr, "%s\n", error.c_str()), 1;
  mocon::Sampler s(*ch, f.k, f.k);
  s.weights = f.weights;
  if (s.state_size() != f.state || !s.SetReference(f.qpos_prev.data(), f.qpos.data(), f.qvel.data(), f.quats.data(), &error) ||
      !s.SetStarts(f.k, f.states.data(), f.mean.data(), f.sd.data(), &error)) {
    return std::fprintf(stderr, "sampler-profile: %s\n", error.empty() ? "state size differs" : error.c_str()), 1;
  }
  std::vector<double> costs(f.count), records((size_t)f.k * s.record_size());
  double best = 0, best_cpu = 0;
  for (int r = 0; r < rounds; r++) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpu_seconds();
    s.Run((uint64_t)(uint32_t)f.seed, f.frame, 0, f.count, f.k, costs.data(), records.data());
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best = std::max(best, f.count / sec);
    best_cpu = std::max(best_cpu, f.count / (cpu_seconds() - c0));
  }
  double cost_sum = 0;
  int finite = 0;
  for (double c : costs) {
    if (std::isfinite(c)) cost_sum += c, finite++;
  }
  mocon::SamplerProfile p;
  s.SetProfile(&p);
  const auto t0 = std::chrono::steady_clock::now();
  s.Run((uint64_t)(uint32_t)f.seed, f.frame, 0, f.count, f.k, costs.data(), records.data());
  const double profiled = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  s.SetProfile(nullptr);
  const double* t = p.mujoco;
  std::printf("{\"samples_per_second\":%.1f,\"samples_per_cpu_second\":%.1f,\"profiled_seconds\":%.6f,\"samples\":%ld,"
              "\"mean_cost\":%.9g,\"finite\":%d,",
              best, best_cpu, profiled, p.samples, cost_sum / std::max(finite, 1), finite);
  std::printf("\"phases\":{\"draw\":%.6f,\"load\":%.6f,\"pd\":%.6f,\"step\":%.6f,\"cost\":%.6f,\"keep\":%.6f},", p.draw,
              p.load, p.pd, p.step, p.cost, p.keep);
  std::printf("\"mujoco\":{\"step\":%.6f,\"forward\":%.6f,\"kinematics\":%.6f,\"inertia\":%.6f,\"collision\":%.6f,"
              "\"make_constraint\":%.6f,\"project_constraint\":%.6f,\"velocity\":%.6f,\"actuation\":%.6f,"
              "\"acceleration\":%.6f,\"solve\":%.6f},",
              t[mjTIMER_STEP], t[mjTIMER_FORWARD], t[mjTIMER_POS_KINEMATICS], t[mjTIMER_POS_INERTIA],
              t[mjTIMER_POS_COLLISION], t[mjTIMER_POS_MAKE], t[mjTIMER_POS_PROJECT], t[mjTIMER_VELOCITY],
              t[mjTIMER_ACTUATION], t[mjTIMER_ACCELERATION], t[mjTIMER_CONSTRAINT]);
  const mjModel* m = s.model();
  std::printf("\"contacts\":{\"world\":%ld,\"self\":%ld,\"self_pairs\":{", p.world_contacts, p.self_contacts);
  bool first = true;
  for (int b1 = 1; b1 < m->nbody; b1++) {
    for (int b2 = b1 + 1; b2 < m->nbody; b2++) {
      const long n = p.self_pairs[(size_t)b1 * m->nbody + b2];
      if (n == 0) continue;
      std::printf("%s\"%s-%s\":%ld", first ? "" : ",", mj_id2name(m, mjOBJ_BODY, b1), mj_id2name(m, mjOBJ_BODY, b2), n);
      first = false;
    }
  }
  std::printf("}}}\n");
  return 0;
}

int main(int argc, char** argv) {
  if (argc >= 3 && std::strcmp(argv[1], "sampler-profile") == 0) return sampler_profile(argc, argv);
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
