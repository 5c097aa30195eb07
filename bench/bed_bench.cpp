// Bed benchmark (issue 5): particle-steps per second on a settled bed, for the chapter's 2178
// particles and for 8x and 64x as many (tiled copies of the same bed, so the local structure and
// the contacts per particle do not change), on 1 and 2 threads, with the linear spring-dashpot law
// with the chapter's bed law (plastic, adhesive, sintering) and with the full chapter law (the
// same with rolling and torsion). With --lammps DIR it also writes the 2178-particle bed as a
// LAMMPS data file and an input deck of the same linear physics (bench/bed_vs_lammps.sh runs it).
//
//   bed_bench SETTLED_RESTART [--settled-8x RESTART] [--lammps DIR] [--quick]
//             [--only LAW:COPIES:THREADS] [--one-contact-loop]
//   bed_bench --core-round-trip
// --core-round-trip prints the time for a value to travel from CPU 0 to CPU 1 and back, on which
// the two-thread rate of the small bed depends.
// --one-contact-loop evaluates the pairs one at a time where the bed would take them in packs
// (Bed::set_pair_loop), to measure what the packs gain.
// --settled-8x gives a bed of 8 x 2178 particles deposited as such (bed_vs_lammps.sh makes it);
// without it the 8x case is 2 x 2 copies stacked twice, whose upper half starts loose.
#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "contactcal/data/parameter_file.h"
#include "contactcal/dem/stages.h"

using namespace contactcal;
using namespace contactcal::dem;

namespace {

const std::string kContact = std::string(CONTACTCAL_SOURCE_DIR) + "/data/sets/params/polystyrene_sinter.json";

// The LAMMPS-comparable physics: linear spring-dashpot normal, linear tangential spring with
// Coulomb yield (no tangential dashpot), no adhesion.
ParameterSet linear_law() {
  return read_parameter_file(kContact, {"normal.model=linear", "normal.stiffness=307.2",
                                        "normal.damping=0.2057", "adhesion.model=none",
                                        "sinter.model=none"});
}
// The chapter's bed law as the bundled file has it: plastic, adhesive, sliding, sintering.
ParameterSet chapter_law() { return read_parameter_file(kContact, {}); }
// The full chapter law: plastic, adhesive, sliding, rolling, torsion, sintering.
ParameterSet full_law() {
  return read_parameter_file(kContact, {"rolling.model=linear", "rolling.stiffness=87.8",
                                        "rolling.mu=0.01", "torsion.model=linear",
                                        "torsion.stiffness=87.8", "torsion.mu=0.01"});
}

// `source` tiled nx x nx laterally and nz times vertically (stacked one layer height apart).
Bed tiled(const Bed& source, const ParameterSet& law, int nx, int nz, int threads) {
  BedConfig config = source.config();
  const std::size_t n = source.particles().size();
  const double copies = nx * nx * nz;
  config.particles = static_cast<double>(n) * copies;
  // box_side = reference_box sqrt(N / 2178): choose reference_box for a box nx times as wide.
  config.reference_box = nx * source.box_side() / std::sqrt(config.particles / 2178.0);
  config.threads = threads;
  Bed bed(law, config);
  double top = 0.0;
  for (std::size_t p = 0; p < n; ++p)
    top = std::max(top, source.particles().position[p].z() + source.particles().radius[p]);
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < nx; ++y)
      for (int x = 0; x < nx; ++x)
        for (std::size_t p = 0; p < n; ++p) {
          const Vec3<double> shift(x * source.box_side(), y * source.box_side(), z * (top + 1e-6));
          bed.add_particle(source.particles().position[p] + shift, source.particles().radius[p]);
        }
  // The settling acceleration of the deposit keeps the contacts closed without adhesion (under
  // the physical g / mass_scale an adhesionless bed unloads and its contacts open).
  StagePhysics physics;
  physics.gravity = config.deposit_acceleration;
  physics.sinter = true;  // a no-op for the linear law (no sinter slot)
  physics.temperature = config.sinter_temperature;
  bed.set_physics(physics);
  return bed;
}

struct Rate {
  double particle_steps_per_second = 0.0;
  double contacts_per_particle = 0.0;
  double list_pairs_per_particle = 0.0;  // pairs in the Verlet list (each once), as LAMMPS's half list
  double steps_per_rebuild = 0.0;  // of the pair list, over the timed steps
};

// The best of three timed runs of `steps` steps (this machine's timings scatter by +-30%).
Rate measure(Bed& bed, int steps) {
  // Pair list built, contacts settled in, the pair loop chosen (Bed::PairLoop::timed).
  for (int s = 0; s < 20 || !bed.pair_loop_chosen(); ++s) bed.step();
  double best = kInfinity;
  const std::size_t rebuilds_before = bed.rebuilds();
  for (int repeat = 0; repeat < 3; ++repeat) {
    const auto start = std::chrono::steady_clock::now();
    for (int s = 0; s < steps; ++s) bed.step();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  const double rebuilds = static_cast<double>(bed.rebuilds() - rebuilds_before);
  return {static_cast<double>(steps) * static_cast<double>(bed.particles().size()) / best,
          bed.coordination_number(),
          static_cast<double>(bed.pairs().i.size()) / static_cast<double>(bed.particles().size()),
          rebuilds > 0.0 ? 3.0 * steps / rebuilds : kInfinity};
}

void write_lammps(const Bed& bed, const ParameterSet& law, const std::filesystem::path& dir,
                  int steps) {
  std::filesystem::create_directories(dir);
  const auto& P = bed.particles();
  const BedConfig& c = bed.config();
  double top = 0.0;
  for (std::size_t p = 0; p < P.size(); ++p) top = std::max(top, P.position[p].z() + P.radius[p]);
  std::ofstream data(dir / "bed.data");
  data << std::setprecision(17) << "contactcal settled bed (SI units)\n\n"
       << P.size() << " atoms\n1 atom types\n\n0 " << bed.box_side() << " xlo xhi\n0 "
       << bed.box_side() << " ylo yhi\n0 " << 3.0 * top << " zlo zhi\n\nAtoms # sphere\n\n";
  const double density = c.mass_scale * bed.parameters().particle.density;
  for (std::size_t p = 0; p < P.size(); ++p)
    data << p + 1 << " 1 " << 2.0 * P.radius[p] << " " << density << " " << P.position[p].x() << " "
         << P.position[p].y() << " " << P.position[p].z() << "\n";
  // The bed's linear law in gran/hooke/history terms: F_n = k_n delta - m_eff gamma_n v_n, so
  // gamma_n = gamma / m_eff (of the mean pair: LAMMPS's damping is per unit mass, ours per
  // contact); tangential spring k_t with Coulomb yield mu and its dashpot per unit mass.
  const ContactModel<double> model = law.particle_particle();
  const auto& normal = std::get<LinearNormal<double>>(model.normal);
  const auto& sliding = std::get<LinearSliding<double>>(model.sliding);
  const double r = 0.5 * (c.min_radius + c.max_radius);
  const double m_eff = 0.5 * density * 4.0 / 3.0 * M_PI * r * r * r;
  const double gamma_n = normal.damping / m_eff, gamma_t = sliding.damping / m_eff;
  std::ostringstream coefficients;
  coefficients << std::setprecision(10) << normal.stiffness << " " << sliding.stiffness << " "
               << gamma_n << " " << gamma_t << " " << sliding.mu << " " << (gamma_t > 0.0 ? 1 : 0);
  std::ofstream deck(dir / "bed.in");
  deck << std::setprecision(10) << "# The same settled bed and physics as contactcal's bed_bench\n"
       << "units si\natom_style sphere\nboundary p p f\nnewton off\ncomm_modify vel yes\n"
       << "read_data bed.data\n"
       << "pair_style gran/hooke/history " << coefficients.str() << "\npair_coeff * *\n"
       << "neighbor " << 0.1 * c.min_radius << " bin\nneigh_modify delay 0 every 1 check yes\n"
       << "fix integrate all nve/sphere\nfix weight all gravity " << c.deposit_acceleration
       << " vector 0 0 -1\n"
       << "fix base all wall/gran hooke/history " << coefficients.str() << " zplane 0.0 NULL\n"
       << "timestep " << bed.time_step() << "\nthermo 1000\nrun 20\n";
  // Three timed runs, as measure() times contactcal's: bed_vs_lammps.sh takes the best of each.
  for (int repeat = 0; repeat < 3; ++repeat) deck << "run " << steps << "\n";
}

}  // namespace

// The time [ns] for a value to go from CPU 0 to CPU 1 and back: two threads, one on each, pass
// a counter between them through one cache line 100000 times; the median of five runs. The
// two-thread bed exchanges its boundary particles' records, totals and histories between the
// cores every step, so its two-thread rate depends on this (docs/performance.md, session 27: on
// an AMD EPYC VM, 334..405 ns while the small bed ran 1.23x on two threads, 102..106 ns while
// it ran 1.75x). Meaningful on an otherwise idle machine (with a build running beside it: over
// 1000 ns). NaN where the process may not run on both CPUs.
double core_round_trip_ns() {
  constexpr int kExchanges = 100000;
  // Each thread on its own CPU (0 and 1), the timing started once the partner runs: without
  // either, the figure scattered from 90 to 1191 ns between runs a minute apart.
  const auto pin_to = [](int cpu) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    pthread_setaffinity_np(pthread_self(), sizeof set, &set);
  };
  cpu_set_t before;
  if (pthread_getaffinity_np(pthread_self(), sizeof before, &before) != 0 ||
      !CPU_ISSET(0, &before) || !CPU_ISSET(1, &before))
    return std::numeric_limits<double>::quiet_NaN();
  pin_to(0);
  std::vector<double> runs;
  for (int run = 0; run < 5; ++run) {
    alignas(64) std::atomic<int> counter{0};
    std::thread partner([&] {
      pin_to(1);
      counter.store(-1, std::memory_order_release);  // running on its CPU: the timing may start
      for (int k = 0; k < kExchanges; ++k) {
        while (counter.load(std::memory_order_acquire) != 2 * k + 1) {
        }
        counter.store(2 * k + 2, std::memory_order_release);
      }
    });
    while (counter.load(std::memory_order_acquire) != -1) {
    }
    const auto start = std::chrono::steady_clock::now();
    for (int k = 0; k < kExchanges; ++k) {
      counter.store(2 * k + 1, std::memory_order_release);
      while (counter.load(std::memory_order_acquire) != 2 * k + 2) {
      }
    }
    const auto end = std::chrono::steady_clock::now();
    partner.join();
    runs.push_back(std::chrono::duration<double, std::nano>(end - start).count() / kExchanges);
  }
  pthread_setaffinity_np(pthread_self(), sizeof before, &before);
  std::sort(runs.begin(), runs.end());
  return runs[runs.size() / 2];
}

int main(int argc, char** argv) {
  if (argc == 2 && std::string(argv[1]) == "--core-round-trip") {
    const double round_trip = core_round_trip_ns();
    if (std::isnan(round_trip))
      std::cout << "core round trip: n/a (the process may not run on CPUs 0 and 1)\n";
    else
      std::cout << "core round trip: " << std::fixed << std::setprecision(0) << round_trip
                << " ns\n";
    return 0;
  }
  if (argc < 2) {
    std::cerr << "usage: bed_bench SETTLED_RESTART [--settled-8x RESTART] [--lammps DIR] [--quick] "
                 "[--only LAW:COPIES:THREADS] [--one-contact-loop]\n"
                 "       bed_bench --core-round-trip\n";
    return 2;
  }
  std::filesystem::path lammps, settled_8x;
  bool quick = false, one_contact_loop = false;
  std::string only;  // e.g. linear:1:1 (law:copies:threads), for perf stat of one case
  for (int a = 2; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--lammps" && a + 1 < argc) lammps = argv[++a];
    else if (arg == "--settled-8x" && a + 1 < argc) settled_8x = argv[++a];
    else if (arg == "--quick") quick = true;
    else if (arg == "--only" && a + 1 < argc) only = argv[++a];
    else if (arg == "--one-contact-loop") one_contact_loop = true;
  }
  try {
    const BedRun settled = read_restart(argv[1]);
    const int base_steps = quick ? 300 : 1000;
    if (!lammps.empty()) write_lammps(settled.bed, linear_law(), lammps, base_steps);
    std::cout << "bed benchmark: settled bed of " << settled.bed.particles().size()
              << " particles, time step " << settled.bed.time_step() << " s\n";
    std::cout << "law     particles  threads  M particle-steps/s  ns/particle-step  contacts/particle  list pairs/particle  steps/rebuild  pair loop\n";
    struct Case {
      std::string law;
      int nx, nz;
    };
    double linear_one_thread = 0.0;
    std::vector<Case> cases{Case{"linear", 1, 1}, Case{"linear", 2, 2}, Case{"linear", 8, 1},
                            Case{"chapter", 1, 1}, Case{"full", 1, 1}, Case{"full", 8, 1}};
    // --only with a bed size the table does not have: nx x nx copies side by side, for a square
    // number of copies (to see at which size the cost per particle-step grows).
    if (!only.empty()) {
      const auto first = only.find(':'), second = only.rfind(':');
      const std::string law = only.substr(0, first);
      const int copies = first != second ? std::atoi(only.substr(first + 1, second - first - 1).c_str()) : 0;
      const int nx = static_cast<int>(std::lround(std::sqrt(std::max(copies, 0))));
      const bool listed = std::any_of(cases.begin(), cases.end(), [&](const Case& k) {
        return law == k.law && copies == k.nx * k.nx * k.nz;
      });
      if (!listed && nx >= 1 && nx * nx == copies &&
          (law == "linear" || law == "chapter" || law == "full")) {
        cases.push_back(Case{law, nx, 1});
      }
    }
    for (const Case& k : cases) {
      for (int threads : {1, 2}) {
        const int copies = k.nx * k.nx * k.nz;
        if (!only.empty() && only != k.law + ":" + std::to_string(copies) + ":" +
                                          std::to_string(threads))
          continue;
        const std::string name = k.law;
        const ParameterSet law = name == "linear"    ? linear_law()
                                 : name == "chapter" ? chapter_law()
                                                     : full_law();
        // The deposited 8x bed when given: the same structure as the 1x one, unlike a stack.
        const bool deposited_8x = copies == 8 && !settled_8x.empty();
        Bed bed = deposited_8x ? tiled(read_restart(settled_8x).bed, law, 1, 1, threads)
                               : tiled(settled.bed, law, k.nx, k.nz, threads);
        if (one_contact_loop) bed.set_pair_loop(Bed::PairLoop::one_contact);
        const int steps = std::max(20, base_steps / copies);
        const Rate rate = measure(bed, steps);
        if (k.law == "linear" && copies == 1 && threads == 1)
          linear_one_thread = rate.particle_steps_per_second;
        std::cout << std::left << std::setw(8) << k.law << std::right << std::setw(9)
                  << bed.particles().size() << std::setw(9) << threads << std::fixed
                  << std::setprecision(2) << std::setw(20) << rate.particle_steps_per_second / 1e6
                  << std::setprecision(1) << std::setw(18) << 1e9 / rate.particle_steps_per_second
                  << std::setprecision(2) << std::setw(19) << rate.contacts_per_particle
                  << std::setw(21) << rate.list_pairs_per_particle
                  << std::setprecision(0) << std::setw(15) << rate.steps_per_rebuild
                  << (bed.pairs_in_packs() ? "  packs" : "  one at a time") << "\n"
                  << std::defaultfloat;
      }
    }
    std::cout << std::setprecision(6) << "contactcal_linear_1thread_particle_steps_per_second "
              << linear_one_thread << "\n";
  } catch (const std::exception& e) {
    std::cerr << "bed_bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
