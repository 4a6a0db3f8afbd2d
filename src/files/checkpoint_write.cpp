// Collective checkpoint writer (layout in io/checkpoint.hpp). Every rank makes the same
// sequence of HDF5 calls; errors are agreed after each step so all ranks fail together.
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <string_view>

#include <sys/statvfs.h>

#include "build_info.hpp"
#include "core/errors.hpp"
#include "files/dataset_docs.hpp"
#include "files/h5_checkpoint.hpp"

namespace meltdem::io {

namespace {

std::string isoNowUtc() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// Rank 0's state on every rank: metadata (shapes, attributes) must be identical everywhere.
CheckpointState broadcastState(MPI_Comm comm, const CheckpointState& in) {
  h5::Bytes b;
  if (h5::rankOf(comm) == 0) {
    b.put(static_cast<std::int64_t>(in.reals.size()));
    for (const auto& [k, v] : in.reals) b.put(k), b.put(v);
    b.put(static_cast<std::int64_t>(in.ints.size()));
    for (const auto& [k, v] : in.ints) b.put(k), b.put(v);
    b.put(static_cast<std::int64_t>(in.fluid.size()));
    for (const auto& [k, v] : in.fluid) b.put(k), b.put(v);
    b.put(in.deck);
  }
  h5::bcast(comm, b.raw());
  CheckpointState out;
  for (std::int64_t n = b.getI(); n > 0; --n) {
    std::string k = b.getS();
    out.reals[k] = b.getV<double>();
  }
  for (std::int64_t n = b.getI(); n > 0; --n) {
    std::string k = b.getS();
    out.ints[k] = b.getV<std::int64_t>();
  }
  for (std::int64_t n = b.getI(); n > 0; --n) {
    std::string k = b.getS();
    out.fluid[k] = b.getV<double>();
  }
  out.deck = b.getS();
  return out;
}

// State names become HDF5 link names under /state; '/' would nest and "int" is the group
// holding the integer entries.
std::string badStateName(const CheckpointState& s) {
  auto bad = [](const std::string& k) { return k.empty() || k.find('/') != std::string::npos; };
  for (const auto& kv : s.reals)
    if (bad(kv.first) || kv.first == "int") return kv.first;
  for (const auto& kv : s.ints)
    if (bad(kv.first)) return kv.first;
  for (const auto& kv : s.fluid)
    if (bad(kv.first)) return kv.first;
  return {};
}

// "" when the folder of `file` has room for `bytes` plus metadata slack.
std::string spaceProblem(const std::string& file, double bytes) {
  std::string folder = std::filesystem::path(file).parent_path().string();
  if (folder.empty()) folder = ".";
  struct statvfs fs {};
  if (statvfs(folder.c_str(), &fs) != 0) return {};  // let the create report it
  const double need = bytes + (1 << 20);
  const double avail = static_cast<double>(fs.f_bavail) * static_cast<double>(fs.f_frsize);
  if (avail >= need) return {};
  return "not enough free space in " + folder + ": the checkpoint needs about " +
         std::to_string(static_cast<long long>(need / 1e6)) + " MB, " +
         std::to_string(static_cast<long long>(avail / 1e6)) + " MB are free";
}

}  // namespace

namespace detail {

void writeCheckpointWith(MPI_Comm comm, const std::string& path, const ParticleStore& store,
                         const std::vector<ContactRecord>& contacts, const CheckpointState& stateIn,
                         const WriteOptions& opt) {
  h5::silence();
  const int rank = h5::rankOf(comm), nRanks = h5::sizeOf(comm);
  const std::string tmp = path + ".tmp";
  auto failure = [&](const std::string& why) {
    return RuntimeFailure("cannot write checkpoint " + path + ": " + why);
  };

  if (auto e = checkSameOnAllRanks(comm, describeCheckpointFields(store), "checkpoint fields");
      !e.empty())
    throw failure(e);
  const CheckpointState state = broadcastState(comm, stateIn);
  if (auto k = badStateName(state); !k.empty())
    throw failure("state entry name '" + k + "' is empty, contains '/' or is the reserved 'int'");
  std::string created = isoNowUtc();
  h5::bcast(comm, created);

  const std::int64_t nLocal = store.nOwned(), nOff = h5::exscan(comm, nLocal),
                     nAll = h5::allSum(comm, nLocal);
  const auto mLocal = static_cast<std::int64_t>(contacts.size());
  const std::int64_t mOff = h5::exscan(comm, mLocal), mAll = h5::allSum(comm, mLocal);

  // A full disk is best caught before the file exists: HDF5 cannot always close a file
  // whose metadata it failed to write (h5::closeFile). Quotas and races still get through.
  std::string spaceErr;
  if (rank == 0) {
    double bytes = static_cast<double>(nAll) *
                       static_cast<double>(store.packedBytes(store.registry().withFlag(kCheckpoint))) +
                   40.0 * static_cast<double>(mAll) + static_cast<double>(state.deck.size());
    for (const auto& kv : state.reals) bytes += 8.0 * static_cast<double>(kv.second.size());
    for (const auto& kv : state.ints) bytes += 8.0 * static_cast<double>(kv.second.size());
    for (const auto& kv : state.fluid) bytes += 8.0 * static_cast<double>(kv.second.size());
    spaceErr = spaceProblem(tmp, bytes);
  }
  if (auto e = h5::agree(comm, spaceErr.empty(), spaceErr); !e.empty()) throw failure(e);

  Lockstep ls(comm);
  h5::Id file, dxpl;
  ls.step([&] {
    h5::Id fapl = h5::fileAccess(comm);
    dxpl = h5::collectiveTransfer();
    file = h5::Id(h5::checkId(H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl),
                              "cannot create " + tmp));
  });
  const bool createdTmp = ls.ok();

  // Phase 1, metadata only: attributes, groups and every dataset (space allocated early, as
  // parallel HDF5 does), then a flush. Phase 2 writes raw data into that space, which dirties
  // no metadata, so a disk filling up during phase 2 leaves a file that still closes cleanly
  // (see h5::closeFile for why that matters).
  struct Pending {
    h5::Id dset;
    h5::Elem elem;
    std::int64_t rows, off, count;
    int cols;
    const void* data;
  };
  std::vector<Pending> pending;
  h5::Id deck;
  std::vector<std::int64_t> ids(contacts.size()), partners(contacts.size());
  std::vector<double> hist(contacts.size() * 3);
  for (std::size_t k = 0; k < contacts.size(); ++k) {
    ids[k] = contacts[k].id;
    partners[k] = contacts[k].partner;
    for (int c = 0; c < 3; ++c) hist[3 * k + static_cast<std::size_t>(c)] = contacts[k].spring[c];
  }
  // State is small and identical everywhere: rank 0 writes it, the others select nothing.
  const std::int64_t mine = rank == 0 ? 1 : 0;

  ls.step([&] {
    h5::writeAttr(file, "format_version", kCheckpointFormatVersion);
    h5::writeAttr(file, "meltdem_version", std::string(build::kVersion));
    h5::writeAttr(file, "git_commit", std::string(build::kGitCommit));
    h5::writeAttr(file, "units", std::string("SI"));
    h5::writeAttr(file, "ranks", nRanks);
    h5::writeAttr(file, "created", created);
    h5::writeAttr(file, "particles", nAll);
    auto group = [&](const char* name) {
      return h5::Id(h5::checkId(H5Gcreate2(file, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                                std::string("cannot create group ") + name));
    };
    auto add = [&](hid_t parent, const std::string& name, h5::Elem e, std::int64_t rows,
                   int cols, int deflate, std::int64_t off, std::int64_t count, const void* data,
                   std::string_view groupName) {
      h5::Id d = h5::createDataset(parent, name, e, rows, cols, deflate);
      const DatasetDoc doc = describeDataset(groupName, name);
      h5::writeAttr(d, "units", doc.units);
      h5::writeAttr(d, "description", doc.description);
      pending.push_back({std::move(d), e, rows, off, count, cols, data});
    };
    h5::Id gp = group("particles"), gc = group("contacts"), gs = group("state"),
           gi = group("state/int");
    for (FieldId f : store.registry().withFlag(kCheckpoint)) {
      const FieldInfo& fi = store.registry().info(f);
      const auto e = fi.type == FieldType::Int64 ? h5::Elem::I64 : h5::Elem::F64;
      add(gp, fi.name, e, nAll, fi.width == 1 ? 0 : fi.width, opt.deflate, nOff, nLocal,
          store.col<unsigned char>(f), "particles");
    }
    add(gc, "id_i", h5::Elem::I64, mAll, 0, opt.deflate, mOff, mLocal, ids.data(), "contacts");
    add(gc, "id_j", h5::Elem::I64, mAll, 0, opt.deflate, mOff, mLocal, partners.data(), "contacts");
    add(gc, "history", h5::Elem::F64, mAll, 3, opt.deflate, mOff, mLocal, hist.data(), "contacts");
    for (const auto& [k, v] : state.reals) {
      const auto n = static_cast<std::int64_t>(v.size());
      add(gs, k, h5::Elem::F64, n, 0, 0, 0, mine * n, v.data(), "state");
    }
    for (const auto& [k, v] : state.ints) {
      const auto n = static_cast<std::int64_t>(v.size());
      add(gi, k, h5::Elem::I64, n, 0, 0, 0, mine * n, v.data(), "state/int");
    }
    if (!state.fluid.empty()) {
      h5::Id gf = group("fluid");
      for (const auto& [k, v] : state.fluid) {
        const auto n = static_cast<std::int64_t>(v.size());
        add(gf, k, h5::Elem::F64, n, 0, 0, 0, mine * n, v.data(), "fluid");
      }
    }
    deck = h5::createStringDataset(file, "deck", state.deck.size());
    h5::writeAttr(deck, "units", std::string());
    h5::writeAttr(deck, "description", std::string("the deck of the run, resolved (variables substituted), UTF-8; "
                                                   "its first lines '# deck_dir DIR' and '# deck_file HASH PATH' name the deck's folder and the files it read"));
  });
  ls.step([&] { h5::checkOk(H5Fflush(file, H5F_SCOPE_GLOBAL), "cannot flush " + tmp); });

  // Phase 2: one step per dataset, so a failed write stops every rank at the same point.
  int written = 0;
  for (const Pending& p : pending)
    ls.step([&] {
      if (p.rows > 0) h5::writeRows(p.dset, p.elem, p.off, p.count, p.cols, p.data, dxpl);
      if (++written == opt.failAfterWrite && rank == nRanks - 1)
        throw h5::Error("injected write failure");
    });
  ls.step([&] { h5::writeString(deck, state.deck, rank == 0, dxpl); });
  pending.clear();
  deck.reset();
  // Closing still writes the superblock and trims the file: check it too.
  ls.step([&] {
    if (auto e = h5::closeFile(file); !e.empty()) throw h5::Error(e);
  });
  file.reset();  // after a failed step: still collective, every rank reaches it

  if (!ls.ok()) {
    if (rank == 0 && createdTmp) std::remove(tmp.c_str());
    throw failure(ls.error());
  }
  MPI_Barrier(comm);
  std::string renameErr;
  if (rank == 0 && std::rename(tmp.c_str(), path.c_str()) != 0)
    renameErr = "cannot rename " + tmp + " to " + path + ": " + std::strerror(errno);
  if (auto e = h5::agree(comm, renameErr.empty(), renameErr); !e.empty()) throw failure(e);
}

}  // namespace detail

void writeCheckpoint(MPI_Comm comm, const std::string& path, const ParticleStore& store,
                     const std::vector<ContactRecord>& contacts, const CheckpointState& state) {
  detail::writeCheckpointWith(comm, path, store, contacts, state, detail::WriteOptions{});
}

}  // namespace meltdem::io
