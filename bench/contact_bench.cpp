// Benchmarks of issue 2: one full contact evaluation (luding_plastic + adhesion + sliding + rolling
// + torsion) and a 10^5-step two-body replay. Targets: < 50 ns per evaluation, < 20 ms per replay.
#include <benchmark/benchmark.h>

#include <vector>

#include "contactcal/contact/packed_law.h"
#include "contactcal/experiments/integrator.h"

namespace contactcal {
namespace {

using V = Vec3<double>;

ContactModel<double> full_model() {
  ContactModel<double> m;
  m.normal = LudingPlasticNormal<double>{1e3, 1e4, 1e-7, 1.0, 1e-6, PlasticForm::chapter};
  m.adhesion = LinearReversibleAdhesion<double>{3e-6, 1e3};
  m.sliding = LinearSliding<double>{2219.0, 1e-6, 0.23};
  m.rolling = LinearRolling<double>{500.0, 1e-7, 7.9e-4, LengthScale::radius};
  m.torsion = LinearTorsion<double>{500.0, 1e-7, 5.6e-3, LengthScale::contact_radius};
  m.resolve(Material{}, Material{});
  return m;
}

// Geometry, kinematics and all five slots of one sphere-sphere contact, history advanced, by
// evaluate(g, k, history): one contact step after step.
template <class Evaluate>
void one_contact_after_another(benchmark::State& state, Evaluate&& evaluate) {
  ContactState<double> history;
  V ri(0.1e-6, 0.2e-6, 16.99e-6), rj(0, 0, 0);
  const V vi(1e-3, -2e-3, -1e-3), wi(10, -20, 30), vj = V::Zero(), wj(-5, 2, 1);
  // Each step moves the centre, as an integrator does, so that the evaluation cannot be hoisted:
  // perpendicular to the separation (the overlap stays 8.5 nm over 10^8 steps), and all three
  // coordinates at once (the step is opaque to the compiler), as an integrator's position update
  // writes them. Moving x alone (the benchmark before session 28) stored 8 bytes that the next
  // geometry loaded as 16 with y: a store the load cannot be forwarded from. As far as the
  // timings tell (this VM has no counters), the load then waits until the store has retired,
  // after the whole evaluation before it, so successive evaluations could not overlap: 13..16 ns
  // more a contact on the AMD VM of sessions 27 and 28 (docs/performance.md, session 28).
  V step(1e-15, -0.5e-15, 0);
  benchmark::DoNotOptimize(step);
  double sink = 0;
  for (auto _ : state) {
    const auto g = sphere_sphere_geometry<double>(ri, 8.5e-6, 1e-11, rj, 8.5e-6, 1e-11);
    const auto k = contact_kinematics<double>(g, vi, wi, vj, wj);
    const auto f = evaluate(g, k, history);
    sink += f.force_on_i.x();
    ri += step;
    benchmark::DoNotOptimize(sink);
  }
  // What the benchmark measured: still in contact, with the sliding spring at its yield limit.
  const auto g = sphere_sphere_geometry<double>(ri, 8.5e-6, 1e-11, rj, 8.5e-6, 1e-11);
  state.counters["overlap_nm"] = 1e9 * g.overlap;
  state.counters["sliding_yielded"] = history.sliding_yielded ? 1 : 0;
}

// The slots dispatched at run time, as the two-body integrator and the fits have them.
void BM_FullContactEvaluation(benchmark::State& state) {
  const auto model = full_model();
  one_contact_after_another(state, [&](const auto& g, const auto& k, auto& history) {
    return model.evaluate(g, k, history, 1e-9);
  });
}
BENCHMARK(BM_FullContactEvaluation);

// The law compiled for its slots (ContactModel::with_fixed_slots) and called out of line as
// evaluate() is: what the slots' run-time dispatch costs one contact.
template <class Law>
__attribute__((noinline)) CONTACTCAL_FLATTEN ContactForces<double> evaluate_out_of_line(
    const Law& law, const ContactGeometry<double>& g, const ContactKinematics<double>& k,
    ContactState<double>& s, double dt) {
  return law(g, k, s, dt, 293.15, nullptr);
}
void BM_FullContactEvaluationFixedSlots(benchmark::State& state) {
  const auto model = full_model();
  model.with_fixed_slots([&](const auto& law) {
    one_contact_after_another(state, [&](const auto& g, const auto& k, auto& history) {
      return evaluate_out_of_line(law, g, k, history, 1e-9);
    });
  });
}
BENCHMARK(BM_FullContactEvaluationFixedSlots);

// 1024 independent contacts, each with its own history, as a DEM force loop sees them.
struct ContactBatch {
  static constexpr int kContacts = 1024;
  std::vector<ContactState<double>> history = std::vector<ContactState<double>>(kContacts);
  std::vector<V> centres = std::vector<V>(kContacts);
  ContactBatch() {
    for (int c = 0; c < kContacts; ++c)
      centres[c] =
          V(0.1e-6 + 1e-9 * (c % 17), 0.2e-6 - 1e-9 * (c % 13), 16.99e-6 + 1e-10 * (c % 7));
  }
  // One step of every contact through `law(g, k, state)`; returns a sum that keeps it alive.
  template <class Law>
  double step(const Law& law) {
    const V rj(0, 0, 0), vi(1e-3, -2e-3, -1e-3), wi(10, -20, 30), vj = V::Zero(), wj(-5, 2, 1);
    double sink = 0;
    for (int c = 0; c < kContacts; ++c) {
      const auto g = sphere_sphere_geometry<double>(centres[c], 8.5e-6, 1e-11, rj, 8.5e-6, 1e-11);
      const auto k = contact_kinematics<double>(g, vi, wi, vj, wj);
      // The outputs a force loop adds to its particles (the bed's pair loop): the rest of the
      // result may be left uncomputed where the law is inlined.
      const auto f = law(g, k, history[c]);
      sink += f.force_on_i.x() + f.torque_on_i.y() + f.torque_on_j.z();
    }
    return sink;
  }
};

void report_per_contact(benchmark::State& state) {
  state.SetItemsProcessed(state.iterations() * ContactBatch::kContacts);
  state.counters["ns_per_contact"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * ContactBatch::kContacts,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// The time per contact when the evaluations can overlap (throughput), where the single-contact
// case above measures the latency of one contact's history chain step to step.
void BM_FullContactEvaluationThroughput(benchmark::State& state) {
  const auto model = full_model();
  ContactBatch batch;
  for (auto _ : state)
    benchmark::DoNotOptimize(batch.step([&](const auto& g, const auto& k, auto& history) {
      return model.evaluate(g, k, history, 1e-9);
    }));
  report_per_contact(state);
}
BENCHMARK(BM_FullContactEvaluationThroughput);

// The same contacts through ContactModel::with_fixed_slots, as the bed's force loop evaluates
// them: the law compiled for its sub-models instead of dispatched slot by slot, and flattened as
// the bed's loop is.
void BM_FullContactEvaluationThroughputFixedSlots(benchmark::State& state) {
  const auto model = full_model();
  ContactBatch batch;
  model.with_fixed_slots([&](const auto& law) CONTACTCAL_FLATTEN {
    for (auto _ : state)
      benchmark::DoNotOptimize(batch.step([&](const auto& g, const auto& k, auto& history) {
        return law(g, k, history, 1e-9, 293.15, nullptr);
      }));
  });
  report_per_contact(state);
}
BENCHMARK(BM_FullContactEvaluationThroughputFixedSlots);

// The same 1024 contacts kPackLanes at a time (packed_law.h: evaluate_contact on packs of contacts),
// each pack's centres gathered from the contacts' own and its forces read lane by lane, as a
// force loop would. `kHistoryInPacks`: the histories stay in pack layout between steps; else each
// step gathers them from, and scatters them back to, one record per contact (the bed's layout).
template <bool kHistoryInPacks>
void BM_FullContactEvaluationPacked(benchmark::State& state) {
  const auto model = full_model();
  ContactBatch batch;
  constexpr int kPacks = ContactBatch::kContacts / kPackLanes;
  std::vector<ContactState<Pack>> packed_history(kPacks);
  model.with_fixed_slots([&](const auto& law) CONTACTCAL_FLATTEN {
    if constexpr (has_packed_form<std::decay_t<decltype(law)>>) {
      const auto packed = packed_law(law);
      const Vec3<Pack> rj = Vec3<Pack>::Zero(), vj = Vec3<Pack>::Zero();
      const Vec3<Pack> vi(Pack(1e-3), Pack(-2e-3), Pack(-1e-3)), wi(Pack(10), Pack(-20), Pack(30)),
          wj(Pack(-5), Pack(2), Pack(1));
      const Pack radius(8.5e-6), mass(1e-11);
      for (auto _ : state) {
        double sink = 0;
        for (int p = 0; p < kPacks; ++p) {
          const auto centre =
              vector_pack_of([&](int lane) { return batch.centres[p * kPackLanes + lane]; });
          const auto g = sphere_sphere_geometry<Pack>(centre, radius, mass, rj, radius, mass);
          const auto k = packed.kinematics(g, vi, wi, vj, wj);
          if constexpr (kHistoryInPacks) {
            const auto f = packed(g, k, packed_history[p], 1e-9, 293.15, nullptr);
            for (int lane = 0; lane < kPackLanes; ++lane) sink += f.force_on_i.x().lane(lane);
          } else {
            std::array<ContactState<double>*, kPackLanes> states;
            for (int lane = 0; lane < kPackLanes; ++lane)
              states[lane] = &batch.history[p * kPackLanes + lane];
            using Law = std::decay_t<decltype(law)>;
            ContactState<Pack> s = gather_states<Law>(states);
            const auto f = packed(g, k, s, 1e-9, 293.15, nullptr);
            scatter_states<Law>(s, states);
            for (int lane = 0; lane < kPackLanes; ++lane) sink += f.force_on_i.x().lane(lane);
          }
        }
        benchmark::DoNotOptimize(sink);
      }
    } else {
      state.SkipWithError("the full law has no packed form");
    }
  });
  report_per_contact(state);
}
BENCHMARK(BM_FullContactEvaluationPacked<true>)->Name("BM_FullContactEvaluationPacked");
BENCHMARK(BM_FullContactEvaluationPacked<false>)
    ->Name("BM_FullContactEvaluationPackedGatherHistory");

// 10^5 velocity-Verlet steps of a sphere held on a wall by a load-controlled flat indenter and
// sheared sideways: two contacts with the full model per step.
void BM_Replay100kSteps(benchmark::State& state) {
  Particle p;
  p.radius = 8.5e-6;
  p.density = 2230;
  const auto model = full_model();
  for (auto _ : state) {
    TwoBodySystem<double> system;
    const auto ball = system.add_sphere(Sphere<double>::from(p, V(0, 0, p.radius)));
    const auto floor = system.add_plane(Plane<double>::fixed(V::Zero(), V::UnitZ()));
    Plane<double> top = Plane<double>::fixed(V(0, 0, 2 * p.radius), -V::UnitZ());
    top.load = [](double) { return 100e-6; };
    top.servo_mass = p.mass();
    top.servo_damping = 1e-5;
    top.prescribed_velocity = [](double) { return Vec3<double>(1e-6, 0, 0); };
    const auto indenter = system.add_plane(top);
    system.add_contact(ball, floor, true, model);
    system.add_contact(ball, indenter, true, model);
    system.set_time_step(system.collision_time(0.0) / 50);
    for (int step = 0; step < 100000; ++step) system.step();
    benchmark::DoNotOptimize(system.spheres()[0].position);
  }
}
BENCHMARK(BM_Replay100kSteps)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace contactcal
