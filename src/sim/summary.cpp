#include "sim/summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numeric>

namespace meltdem {

namespace {
std::string num(double v) {
  if (!std::isfinite(v)) return "null";  // JSON has no NaN or infinity
  char b[64];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}
}  // namespace

std::string Summary::toJson() const {
  std::string s = "{\n";
  s += "  \"status\": \"" + status + "\",\n";
  s += "  \"step\": " + std::to_string(step) + ",\n";
  s += "  \"time\": " + num(time) + ",\n";
  s += "  \"particles\": " + std::to_string(particles) + ",\n";
  s += "  \"lost_particles\": " + std::to_string(lostParticles) + ",\n";
  s += "  \"melted_particles\": " + std::to_string(meltedParticles) + ",\n";
  s += "  \"melt_out_time\": " + (meltOutTime >= 0 ? num(meltOutTime) : std::string("null")) + ",\n";
  s += "  \"wall_s\": " + num(wallSeconds) + ",\n";
  s += "  \"particle_steps_per_s\": " + num(particleStepsPerSecond) + ",\n";
  s += "  \"max_overlap_ratio\": " + num(maxOverlapRatio) + ",\n";
  s += "  \"max_abs_energy_error\": " + num(maxEnergyError) + ",\n";
  s += "  \"max_abs_mass_error\": " + num(maxMassError) + ",\n";
  s += "  \"max_abs_mech_energy_drift\": " + num(maxMechEnergyDrift) + ",\n";
  s += "  \"max_abs_momentum_drift\": " + num(maxMomentumDrift) + ",\n";
  s += "  \"max_dt_rayleigh_fraction\": " + num(maxDtRayleighFraction) + ",\n";
  s += "  \"max_dt_hertz_fraction\": " + num(maxDtHertzFraction) + ",\n";
  s += "  \"max_dt_thermal_fraction\": " + num(maxDtThermalFraction) + ",\n";
  s += "  \"checksum\": \"" + checksum + "\",\n";
  s += "  \"insertions\": [";
  for (std::size_t i = 0; i < insertions.size(); ++i) {
    const InsertionRecord& r = insertions[i];
    s += i ? ", " : "";
    s += "{\"id\": \"" + r.id + "\", \"unit\": \"" + (r.massRate ? "kg" : "particles") + "\", \"scheduled\": " + num(r.scheduled) +
         ", \"delivered\": " + num(r.delivered) + ", \"shortfall\": " + num(r.shortfall) +
         ", \"particles\": " + std::to_string(r.particles) + ", \"melted\": " + std::to_string(r.melted) +
         ", \"melt_out_time\": " + (r.meltOutTime >= 0 ? num(r.meltOutTime) : "null") + "}";
  }
  s += "],\n";
  s += "  \"runs\": [";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    s += i ? ", " : "";
    s += "{\"steps\": " + std::to_string(runs[i].steps) + ", \"wall_s\": " + num(runs[i].wallSeconds) +
         ", \"particle_steps_per_s\": " + num(runs[i].particleStepsPerSecond) +
         ", \"contacts_per_particle\": " + num(runs[i].contactsPerParticle) + "}";
  }
  s += "]\n}\n";
  return s;
}

std::string stateChecksum(MPI_Comm comm, const ParticleStore& store) {
  constexpr int kWords = 7;  // id, x(3), v(3) as raw 64-bit words
  const int n = store.nOwned();
  std::vector<std::uint64_t> local(static_cast<std::size_t>(n) * kWords);
  for (int i = 0; i < n; ++i) {
    std::uint64_t* w = local.data() + static_cast<std::size_t>(i) * kWords;
    std::memcpy(w, &store.id()[i], 8);
    std::memcpy(w + 1, store.x()[i].data(), 24);
    std::memcpy(w + 4, store.v()[i].data(), 24);
  }
  int size = 1, rank = 0;
  MPI_Comm_size(comm, &size);
  MPI_Comm_rank(comm, &rank);
  int count = static_cast<int>(local.size());
  std::vector<int> counts(static_cast<std::size_t>(size)), displs(static_cast<std::size_t>(size));
  MPI_Gather(&count, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm);
  int total = 0;
  for (int r = 0; r < size; ++r) displs[static_cast<std::size_t>(r)] = total, total += counts[static_cast<std::size_t>(r)];
  std::vector<std::uint64_t> all(rank == 0 ? static_cast<std::size_t>(total) : 0);
  MPI_Gatherv(local.data(), count, MPI_UINT64_T, all.data(), counts.data(), displs.data(),
              MPI_UINT64_T, 0, comm);
  char hex[17] = {0};
  if (rank == 0) {
    const std::size_t np = all.size() / kWords;
    std::vector<std::size_t> order(np);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return static_cast<std::int64_t>(all[a * kWords]) < static_cast<std::int64_t>(all[b * kWords]);
    });
    std::uint64_t h = 1469598103934665603ULL;
    for (std::size_t k : order)
      for (int w = 0; w < kWords; ++w) {
        std::uint64_t word = all[k * kWords + static_cast<std::size_t>(w)];
        for (int b = 0; b < 8; ++b) {
          h ^= (word >> (8 * b)) & 0xffu;
          h *= 1099511628211ULL;
        }
      }
    std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  }
  MPI_Bcast(hex, 17, MPI_CHAR, 0, comm);
  return std::string(hex);
}

}  // namespace meltdem
