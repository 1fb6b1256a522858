// The sampler part of the C ABI (mocon.h).
#include <memory>
#include <string>

#include "mocon.h"
#include "mocon_error.h"
#include "sampler.h"
#include "sim.h"

struct mc_sampler {
  std::unique_ptr<mocon::Sampler> s;
};

extern "C" {

mc_sampler* mc_sampler_create(const mc_character* ch, int max_starts, int max_keep) {
  return mocon::guarded<mc_sampler*>(nullptr, [&]() -> mc_sampler* {
    if (max_starts < 1 || max_starts > 4096 || max_keep < 0 || max_keep > 4096) {
      return mocon::fail<mc_sampler*>(nullptr, "mc_sampler_create: max_starts 1..4096 and max_keep 0..4096 expected");
    }
    return new mc_sampler{std::make_unique<mocon::Sampler>(*ch->ch, max_starts, max_keep)};
  });
}

void mc_sampler_free(mc_sampler* s) { delete s; }

int mc_sampler_record_size(const mc_sampler* s) { return s->s->record_size(); }

void mc_sampler_set_weights(mc_sampler* s, const double* w) {
  s->s->weights = mocon::CostWeights{w[MC_COST_POSE], w[MC_COST_ROOT], w[MC_COST_EFFECTOR], w[MC_COST_BALANCE], w[MC_COST_COM], w[MC_COST_STANCE]};
}

int mc_sampler_set_reference(mc_sampler* s, const double* qpos_prev, const double* qpos, const double* qvel,
                             const double* step_quats) {
  std::string error;
  if (!s->s->SetReference(qpos_prev, qpos, qvel, step_quats, &error)) return mocon::fail(-1, error);
  mocon::clear_error();
  return 0;
}

void mc_sampler_set_planted(mc_sampler* s, int left, int right) { s->s->SetPlanted(left != 0, right != 0); }

int mc_sampler_set_starts(mc_sampler* s, int k, const double* states, const double* mean, const double* std) {
  std::string error;
  if (!s->s->SetStarts(k, states, mean, std, &error)) return mocon::fail(-1, error);
  mocon::clear_error();
  return 0;
}

int mc_sampler_run(mc_sampler* s, int seed, int frame, int first, int count, int keep, double* costs,
                   double* records) {
  return mocon::guarded<int>(-1, [&]() {
    if (count < 0 || first < 0) return mocon::fail(-1, "mc_sampler_run: first and count must be >= 0");
    const int kept = s->s->Run((uint64_t)(uint32_t)seed, frame, first, count, keep, costs, records);
    mocon::clear_error();
    return kept;
  });
}

int mc_sampler_optimize(mc_sampler* s, int start, int seed, int frame, int generations, int population, double sigma0,
                        double* mean, double* std, double* record) {
  return mocon::guarded<int>(-1, [&]() {
    if (generations < 1 || generations > 10000 || population < 2 || population > 4096 || !(sigma0 > 0)) {
      return mocon::fail(-1, "mc_sampler_optimize: generations 1..10000, population 2..4096 and sigma0 > 0 expected");
    }
    if (start < 0 || start >= s->s->starts()) {
      return mocon::fail(-1, "mc_sampler_optimize: start " + std::to_string(start) + " is not a set start state");
    }
    const long evals = s->s->Optimize(start, (uint64_t)(uint32_t)seed, frame, generations, population, sigma0, mean, std, record);
    mocon::clear_error();
    return (int)evals;
  });
}

}  // extern "C"
