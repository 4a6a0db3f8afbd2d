#include "parallel/comm.hpp"

#include <cmath>
#include <cstring>
#include <sstream>

#include "core/errors.hpp"

namespace meltdem {

namespace {
int orNull(int r) { return r < 0 ? MPI_PROC_NULL : r; }

std::vector<FieldId> fieldsWith(const ParticleStore& s, std::uint32_t flags) {
  std::vector<FieldId> out;
  for (FieldId f = 0; f < s.registry().size(); ++f)
    if (s.registry().info(f).flags & flags) out.push_back(f);
  return out;
}
}  // namespace

Comm::Comm(MPI_Comm comm, Decomposition decomp) : comm_(comm), decomp_(std::move(decomp)) {}

void Comm::exchangeBytes(int sendRank, const std::vector<unsigned char>& out, int recvRank,
                         std::vector<unsigned char>& in) {
  std::uint64_t nOut = out.size(), nIn = 0;
  MPI_Sendrecv(&nOut, 1, MPI_UINT64_T, orNull(sendRank), 11, &nIn, 1, MPI_UINT64_T,
               orNull(recvRank), 11, comm_, MPI_STATUS_IGNORE);
  if (recvRank < 0) nIn = 0;
  in.resize(nIn);
  MPI_Sendrecv(out.data(), static_cast<int>(nOut), MPI_BYTE, orNull(sendRank), 12, in.data(),
               static_cast<int>(nIn), MPI_BYTE, orNull(recvRank), 12, comm_, MPI_STATUS_IGNORE);
}

MigrateResult Comm::migrate(ParticleStore& store, MigrationPayload* payload, bool wrap,
                           const std::function<void(int)>& beforeRemove, bool removeLost) {
  MigrateResult result;
  store.clearGhosts();
  swaps_.clear();
  const Vec3 lo = decomp_.lo(), hi = decomp_.hi(), len = decomp_.length();
  const int n = store.nOwned();
  const int nranks = decomp_.nranks();
  const int me = decomp_.rank();
  std::vector<char> leaving(static_cast<std::size_t>(n), 0);
  std::vector<int> dest(static_cast<std::size_t>(n), me);
  Vec3* x = store.x();
  for (int i = 0; i < n; ++i) {
    bool lost = false;
    for (int a = 0; a < 3; ++a) {
      double& c = x[i][a];
      if (decomp_.periodic(a)) {
        // One wrap is enough: a particle never moves more than the skin between rebuilds.
        if (!wrap) continue;
        if (c >= hi[a]) c -= len[a];
        else if (c < lo[a]) c += len[a];
      } else if ((c < lo[a] || c > hi[a]) && removeLost) {
        lost = true;
      }
    }
    if (!std::isfinite(x[i].squaredNorm())) lost = true;  // reported by the caller's NaN check
    if (lost) {
      leaving[static_cast<std::size_t>(i)] = 1;
      dest[static_cast<std::size_t>(i)] = -1;
      result.lostIds.push_back(store.id()[i]);
      result.lostPositions.push_back(x[i]);
      if (payload) payload->drop(store.id()[i]);
      if (beforeRemove) beforeRemove(i);
      continue;
    }
    const int owner = decomp_.ownerOf(x[i]);
    if (owner != me) {
      leaving[static_cast<std::size_t>(i)] = 1;
      dest[static_cast<std::size_t>(i)] = owner;
    }
  }

  if (nranks > 1) {
    const std::vector<FieldId> fields = fieldsWith(store, kMigrate);
    const std::size_t fixedBytes = store.packedBytes(fields);
    std::vector<std::vector<unsigned char>> out(static_cast<std::size_t>(nranks));
    std::vector<unsigned char> extra;
    for (int i = 0; i < n; ++i) {
      const int d = dest[static_cast<std::size_t>(i)];
      if (!leaving[static_cast<std::size_t>(i)] || d < 0) continue;
      auto& buf = out[static_cast<std::size_t>(d)];
      const std::size_t at = buf.size();
      buf.resize(at + fixedBytes + sizeof(std::uint64_t));
      store.pack(i, fields, buf.data() + at);
      extra.clear();
      if (payload) payload->take(store.id()[i], extra);
      const std::uint64_t ne = extra.size();
      std::memcpy(buf.data() + at + fixedBytes, &ne, sizeof ne);
      buf.insert(buf.end(), extra.begin(), extra.end());
    }
    std::vector<int> sendCounts(static_cast<std::size_t>(nranks)), recvCounts(static_cast<std::size_t>(nranks));
    for (int r = 0; r < nranks; ++r) sendCounts[static_cast<std::size_t>(r)] = static_cast<int>(out[static_cast<std::size_t>(r)].size());
    MPI_Alltoall(sendCounts.data(), 1, MPI_INT, recvCounts.data(), 1, MPI_INT, comm_);
    std::vector<int> sdispl(static_cast<std::size_t>(nranks)), rdispl(static_cast<std::size_t>(nranks));
    int stot = 0, rtot = 0;
    for (int r = 0; r < nranks; ++r) {
      sdispl[static_cast<std::size_t>(r)] = stot;
      rdispl[static_cast<std::size_t>(r)] = rtot;
      stot += sendCounts[static_cast<std::size_t>(r)];
      rtot += recvCounts[static_cast<std::size_t>(r)];
    }
    std::vector<unsigned char> sendBuf(static_cast<std::size_t>(stot)), recvBuf(static_cast<std::size_t>(rtot));
    for (int r = 0; r < nranks; ++r)
      if (!out[static_cast<std::size_t>(r)].empty())
        std::memcpy(sendBuf.data() + sdispl[static_cast<std::size_t>(r)], out[static_cast<std::size_t>(r)].data(), out[static_cast<std::size_t>(r)].size());
    MPI_Alltoallv(sendBuf.data(), sendCounts.data(), sdispl.data(), MPI_BYTE, recvBuf.data(),
                  recvCounts.data(), rdispl.data(), MPI_BYTE, comm_);
    store.removeOwned(leaving);
    // Arrivals in rank order then send order: deterministic for a given decomposition.
    std::size_t p = 0;
    while (p < recvBuf.size()) {
      const int i = store.appendOwned();
      store.unpack(i, fields, recvBuf.data() + p);
      p += fixedBytes;
      std::uint64_t ne = 0;
      std::memcpy(&ne, recvBuf.data() + p, sizeof ne);
      p += sizeof ne;
      if (payload) payload->adopt(store.id()[i], recvBuf.data() + p, ne);
      p += ne;
    }
  } else {
    store.removeOwned(leaving);
  }
  return result;
}

std::optional<Comm::CutoffMisfit> Comm::cutoffMisfit(double cutoff) const {
  for (int a = 0; a < 3; ++a) {
    const std::string axis(1, static_cast<char>('x' + a));
    const double len = decomp_.length()[a];
    if (decomp_.periodic(a) && len < 2 * cutoff) {
      std::ostringstream m;
      m << "the periodic box is " << len << " m long in " << axis << ", less than twice the interaction cutoff (" << cutoff << " m)";
      return CutoffMisfit{m.str(), "enlarge the domain in " + axis + " or use smaller particles"};
    }
    if (decomp_.grid(a) > 1) {
      const auto& c = decomp_.cuts(a);
      for (std::size_t k = 0; k + 1 < c.size(); ++k) {
        if (c[k + 1] - c[k] < cutoff) {
          std::ostringstream m;
          m << "a subdomain is " << (c[k + 1] - c[k]) << " m thin in " << axis << ", less than the interaction cutoff (" << cutoff
            << " m)";
          return CutoffMisfit{m.str(), "use fewer ranks along " + axis + " (processors command) or fewer MPI ranks"};
        }
      }
    }
  }
  return std::nullopt;
}

double Comm::cutoffRoom() const {
  double room = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (decomp_.periodic(a)) room = std::min(room, 0.5 * decomp_.length()[a]);
    if (decomp_.grid(a) > 1) {
      const auto& c = decomp_.cuts(a);
      for (std::size_t k = 0; k + 1 < c.size(); ++k) room = std::min(room, c[k + 1] - c[k]);
    }
  }
  return room;
}

void Comm::checkCutoff(double cutoff) const {
  if (const auto misfit = cutoffMisfit(cutoff)) throw RuntimeFailure(misfit->what + "; " + misfit->remedy);
}

void Comm::exchangeGhosts(ParticleStore& store, double cutoff) {
  store.clearGhosts();
  swaps_.clear();
  const std::vector<FieldId> fields = fieldsWith(store, kBorder | kForward);
  const std::size_t fixedBytes = store.packedBytes(fields);
  const std::size_t recBytes = fixedBytes + sizeof(Vec3);
  const Vec3 subLo = decomp_.subLo(), subHi = decomp_.subHi(), len = decomp_.length();
  const auto& coords = decomp_.coords();
  std::vector<unsigned char> out, in;
  for (int a = 0; a < 3; ++a) {
    // Candidates: owned particles and the ghosts of earlier axes (edges and corners).
    const int nCand = store.size();
    for (int dir : {-1, +1}) {
      Swap s;
      s.axis = a;
      s.dir = dir;
      s.sendRank = decomp_.neighbor(a, dir);
      s.recvRank = decomp_.neighbor(a, -dir);
      // Crossing the periodic seam shifts the image by a whole box length.
      const bool atLowEdge = coords[static_cast<std::size_t>(a)] == 0;
      const bool atHighEdge = coords[static_cast<std::size_t>(a)] == decomp_.grid(a) - 1;
      if (dir < 0 && atLowEdge) s.sendShift[a] = len[a];
      if (dir > 0 && atHighEdge) s.sendShift[a] = -len[a];
      if (s.sendRank >= 0) {
        const Vec3* x = store.x();
        const Vec3* sh = store.shift();
        for (int i = 0; i < nCand; ++i) {
          const double c = x[i][a] + sh[i][a];
          if (dir < 0 ? (c < subLo[a] + cutoff) : (c >= subHi[a] - cutoff)) s.sendList.push_back(i);
        }
      }
      out.resize(s.sendList.size() * recBytes);
      for (std::size_t k = 0; k < s.sendList.size(); ++k) {
        const int i = s.sendList[k];
        store.pack(i, fields, out.data() + k * recBytes);
        const Vec3 shifted = store.shift()[i] + s.sendShift;
        std::memcpy(out.data() + k * recBytes + fixedBytes, shifted.data(), sizeof(Vec3));
      }
      exchangeBytes(s.sendRank, out, s.recvRank, in);
      s.recvFirst = store.size();
      s.recvCount = static_cast<int>(in.size() / recBytes);
      for (int k = 0; k < s.recvCount; ++k) {
        const int g = store.appendGhost();
        const unsigned char* p = in.data() + static_cast<std::size_t>(k) * recBytes;
        store.unpack(g, fields, p);
        std::memcpy(store.shift()[g].data(), p + fixedBytes, sizeof(Vec3));
      }
      swaps_.push_back(std::move(s));
    }
  }
}

void Comm::updateGhosts(ParticleStore& store, const std::vector<FieldId>& fields) {
  if (fields.empty()) return;
  const std::size_t bytes = store.packedBytes(fields);
  std::vector<unsigned char> out, in;
  for (const Swap& s : swaps_) {
    if (s.sendRank < 0 && s.recvRank < 0) continue;  // no neighbour on this side
    out.resize(s.sendList.size() * bytes);
    for (std::size_t k = 0; k < s.sendList.size(); ++k) store.pack(s.sendList[k], fields, out.data() + k * bytes);
    // Both sides know the counts since exchangeGhosts: one message each way, no size first.
    in.resize(static_cast<std::size_t>(s.recvCount) * bytes);
    MPI_Sendrecv(out.data(), static_cast<int>(out.size()), MPI_BYTE, orNull(s.sendRank), 13, in.data(),
                 static_cast<int>(in.size()), MPI_BYTE, orNull(s.recvRank), 13, comm_, MPI_STATUS_IGNORE);
    for (int k = 0; k < s.recvCount; ++k)
      store.unpack(s.recvFirst + k, fields, in.data() + static_cast<std::size_t>(k) * bytes);
  }
}

void Comm::reverseSum(ParticleStore& store, const std::vector<FieldId>& fields) {
  for (FieldId f : fields)
    if (store.registry().info(f).type != FieldType::Double)
      throw std::logic_error("reverseSum of a non-double field");
  const std::size_t bytes = store.packedBytes(fields);
  std::vector<unsigned char> out, in;
  for (auto it = swaps_.rbegin(); it != swaps_.rend(); ++it) {
    const Swap& s = *it;
    out.resize(static_cast<std::size_t>(s.recvCount) * bytes);
    for (int k = 0; k < s.recvCount; ++k)
      store.pack(s.recvFirst + k, fields, out.data() + static_cast<std::size_t>(k) * bytes);
    exchangeBytes(s.recvRank, out, s.sendRank, in);
    for (std::size_t k = 0; k < s.sendList.size() && (k + 1) * bytes <= in.size(); ++k) {
      const unsigned char* p = in.data() + k * bytes;
      for (FieldId f : fields) {
        const int w = store.registry().info(f).width;
        double* dst = store.col<double>(f) + static_cast<std::size_t>(s.sendList[k]) * static_cast<std::size_t>(w);
        for (int c = 0; c < w; ++c) {
          double val;
          std::memcpy(&val, p, sizeof val);
          dst[c] += val;
          p += sizeof val;
        }
      }
    }
  }
}

}  // namespace meltdem
