#include "files/h5_util.hpp"

#include <algorithm>
#include <cstring>

namespace meltdem::io::h5 {

void silence() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

namespace {
herr_t collect(unsigned, const H5E_error2_t* e, void* data) {
  auto* out = static_cast<std::vector<std::string>*>(data);
  if (e->desc && *e->desc) out->emplace_back(e->desc);
  return 0;
}
}  // namespace

std::string lastReason() {
  std::vector<std::string> descs;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, collect, &descs);
  H5Eclear2(H5E_DEFAULT);
  if (descs.empty()) return "unknown HDF5 error";
  // The outermost entry says what failed, the innermost why (errno text, truncation, ...).
  if (descs.size() == 1 || descs.front() == descs.back()) return descs.front();
  return descs.front() + ": " + descs.back();
}

void fail(const std::string& what) { throw Error(what + " (HDF5: " + lastReason() + ")"); }

void Id::reset() {
  if (id_ < 0) return;
  switch (H5Iget_type(id_)) {
    case H5I_FILE: closeFile(*this); return;
    case H5I_GROUP: H5Gclose(id_); break;
    case H5I_DATASET: H5Dclose(id_); break;
    case H5I_DATASPACE: H5Sclose(id_); break;
    case H5I_DATATYPE: H5Tclose(id_); break;
    case H5I_ATTR: H5Aclose(id_); break;
    case H5I_GENPROP_LST: H5Pclose(id_); break;
    default: break;
  }
  H5Eclear2(H5E_DEFAULT);
  id_ = -1;
}

std::string closeFile(Id& file) {
  const hid_t f = file.release();
  if (f < 0) return {};
  if (H5Fclose(f) >= 0) return {};
  std::string why = "cannot close file (HDF5: " + lastReason() + ")";
  H5Eclear2(H5E_DEFAULT);
  return why;
}

Id fileAccess(MPI_Comm comm) {
  Id fapl(checkId(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate"));
  checkOk(H5Pset_fapl_mpio(fapl, comm, MPI_INFO_NULL), "H5Pset_fapl_mpio");
  // One rank writes metadata after collective agreement instead of every rank racing.
  checkOk(H5Pset_coll_metadata_write(fapl, true), "H5Pset_coll_metadata_write");
  return fapl;
}

Id serialAccess() {
  Id fapl(checkId(H5Pcreate(H5P_FILE_ACCESS), "H5Pcreate"));
  // Read-only inspection needs no lock, and flock fails on some network file systems.
  checkOk(H5Pset_file_locking(fapl, false, true), "H5Pset_file_locking");
  return fapl;
}

Id collectiveTransfer() {
  Id dxpl(checkId(H5Pcreate(H5P_DATASET_XFER), "H5Pcreate"));
  checkOk(H5Pset_dxpl_mpio(dxpl, H5FD_MPIO_COLLECTIVE), "H5Pset_dxpl_mpio");
  return dxpl;
}

hid_t memType(Elem e) { return e == Elem::F64 ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64; }
hid_t fileType(Elem e) { return e == Elem::F64 ? H5T_IEEE_F64LE : H5T_STD_I64LE; }

namespace {
Id simpleSpace(std::int64_t rows, int cols) {
  const hsize_t dims[2] = {static_cast<hsize_t>(rows), static_cast<hsize_t>(cols)};
  return Id(checkId(H5Screate_simple(cols > 0 ? 2 : 1, dims, nullptr), "H5Screate_simple"));
}

// Memory and file selections for rows [offset, offset + count) of a dataset.
void selectRows(hid_t dset, std::int64_t offset, std::int64_t count, int cols, Id& mem,
                Id& file) {
  file = Id(checkId(H5Dget_space(dset), "H5Dget_space"));
  mem = simpleSpace(std::max<std::int64_t>(count, 1), cols);
  if (count == 0) {
    checkOk(H5Sselect_none(file), "H5Sselect_none");
    checkOk(H5Sselect_none(mem), "H5Sselect_none");
    return;
  }
  const hsize_t start[2] = {static_cast<hsize_t>(offset), 0};
  const hsize_t n[2] = {static_cast<hsize_t>(count), static_cast<hsize_t>(cols)};
  checkOk(H5Sselect_hyperslab(file, H5S_SELECT_SET, start, nullptr, n, nullptr),
          "H5Sselect_hyperslab");
}
}  // namespace

Id createDataset(hid_t parent, const std::string& name, Elem e, std::int64_t rows, int cols,
                 int deflate) {
  Id space = simpleSpace(rows, cols);
  Id dcpl(checkId(H5Pcreate(H5P_DATASET_CREATE), "H5Pcreate"));
  // Every element is written, so skip the fill pass parallel HDF5 would otherwise make at
  // (early) allocation: it doubles the bytes written for uncompressed datasets.
  checkOk(H5Pset_fill_time(dcpl, H5D_FILL_TIME_NEVER), "H5Pset_fill_time");
  if (deflate > 0 && rows > 0 && H5Zfilter_avail(H5Z_FILTER_DEFLATE) > 0) {
    const std::size_t rowBytes = static_cast<std::size_t>(std::max(cols, 1)) * 8;
    const auto chunkRows = std::clamp<std::int64_t>(
        static_cast<std::int64_t>(kChunkBytes / rowBytes), 1, rows);
    const hsize_t chunk[2] = {static_cast<hsize_t>(chunkRows), static_cast<hsize_t>(cols)};
    checkOk(H5Pset_chunk(dcpl, cols > 0 ? 2 : 1, chunk), "H5Pset_chunk");
    checkOk(H5Pset_shuffle(dcpl), "H5Pset_shuffle");  // byte planes compress far better
    checkOk(H5Pset_deflate(dcpl, static_cast<unsigned>(deflate)), "H5Pset_deflate");
  }
  return Id(checkId(H5Dcreate2(parent, name.c_str(), fileType(e), space, H5P_DEFAULT, dcpl,
                               H5P_DEFAULT),
                    "cannot create dataset " + name));
}

void writeRows(hid_t dset, Elem e, std::int64_t offset, std::int64_t count, int cols,
               const void* data, hid_t dxpl) {
  Id mem, file;
  selectRows(dset, offset, count, cols, mem, file);
  static const double dummy = 0;  // HDF5 rejects a null buffer even for an empty selection
  checkOk(H5Dwrite(dset, memType(e), mem, file, dxpl, count > 0 ? data : &dummy), "H5Dwrite");
}

void readRows(hid_t dset, Elem e, std::int64_t offset, std::int64_t count, int cols, void* data,
              hid_t dxpl) {
  Id mem, file;
  selectRows(dset, offset, count, cols, mem, file);
  double dummy = 0;
  checkOk(H5Dread(dset, memType(e), mem, file, dxpl, count > 0 ? data : &dummy), "H5Dread");
}

namespace {
void writeScalarAttr(hid_t obj, const char* name, hid_t ftype, hid_t mtype, const void* v) {
  Id space(checkId(H5Screate(H5S_SCALAR), "H5Screate"));
  Id a(checkId(H5Acreate2(obj, name, ftype, space, H5P_DEFAULT, H5P_DEFAULT),
               std::string("cannot create attribute ") + name));
  checkOk(H5Awrite(a, mtype, v), std::string("cannot write attribute ") + name);
}

Id stringType(std::size_t len) {
  Id t(checkId(H5Tcopy(H5T_C_S1), "H5Tcopy"));
  checkOk(H5Tset_size(t, len + 1), "H5Tset_size");
  checkOk(H5Tset_strpad(t, H5T_STR_NULLTERM), "H5Tset_strpad");
  checkOk(H5Tset_cset(t, H5T_CSET_UTF8), "H5Tset_cset");  // decks and names are UTF-8 text
  return t;
}

// Reads a string from an attribute or dataset whatever its string flavour.
std::string readString(hid_t obj, bool isAttr, const std::string& what) {
  Id t(checkId(isAttr ? H5Aget_type(obj) : H5Dget_type(obj), "get type"));
  if (H5Tget_class(t) != H5T_STRING) throw Error(what + " is not a string");
  Id space(checkId(isAttr ? H5Aget_space(obj) : H5Dget_space(obj), "get space"));
  if (H5Sget_simple_extent_npoints(space) != 1) throw Error(what + " is not a single string");
  if (H5Tis_variable_str(t) > 0) {
    Id mt(checkId(H5Tcopy(H5T_C_S1), "H5Tcopy"));
    checkOk(H5Tset_size(mt, H5T_VARIABLE), "H5Tset_size");
    checkOk(H5Tset_cset(mt, H5Tget_cset(t)), "H5Tset_cset");  // HDF5 converts no character sets
    char* p = nullptr;
    checkOk(isAttr ? H5Aread(obj, mt, &p) : H5Dread(obj, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, &p),
            "cannot read " + what);
    std::string s = p ? p : "";
    H5free_memory(p);
    return s;
  }
  const std::size_t n = H5Tget_size(t);
  Id mt(checkId(H5Tcopy(H5T_C_S1), "H5Tcopy"));
  checkOk(H5Tset_size(mt, n), "H5Tset_size");
  checkOk(H5Tset_strpad(mt, H5T_STR_NULLPAD), "H5Tset_strpad");
  checkOk(H5Tset_cset(mt, H5Tget_cset(t)), "H5Tset_cset");  // ASCII (older files) or UTF-8
  std::string s(n, '\0');
  checkOk(isAttr ? H5Aread(obj, mt, s.data())
                 : H5Dread(obj, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, s.data()),
          "cannot read " + what);
  s.resize(std::strlen(s.c_str()));
  return s;
}
}  // namespace

void writeAttr(hid_t obj, const char* name, std::int64_t value) {
  writeScalarAttr(obj, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &value);
}
void writeAttr(hid_t obj, const char* name, int value) {
  writeScalarAttr(obj, name, H5T_STD_I32LE, H5T_NATIVE_INT, &value);
}
void writeAttr(hid_t obj, const char* name, double value) {
  writeScalarAttr(obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value);
}
void writeAttr(hid_t obj, const char* name, const std::string& value) {
  Id t = stringType(value.size());
  writeScalarAttr(obj, name, t, t, value.c_str());
}

bool readAttr(hid_t obj, const char* name, std::int64_t& value) {
  if (H5Aexists(obj, name) <= 0) return false;
  Id a(checkId(H5Aopen(obj, name, H5P_DEFAULT), std::string("cannot open attribute ") + name));
  Id t(checkId(H5Aget_type(a), "H5Aget_type"));
  Id space(checkId(H5Aget_space(a), "H5Aget_space"));
  if (H5Tget_class(t) != H5T_INTEGER || H5Sget_simple_extent_npoints(space) != 1)
    throw Error(std::string("attribute ") + name + " is not a single integer");
  checkOk(H5Aread(a, H5T_NATIVE_INT64, &value), std::string("cannot read attribute ") + name);
  return true;
}

bool readAttr(hid_t obj, const char* name, double& value) {
  if (H5Aexists(obj, name) <= 0) return false;
  Id a(checkId(H5Aopen(obj, name, H5P_DEFAULT), std::string("cannot open attribute ") + name));
  Id t(checkId(H5Aget_type(a), "H5Aget_type"));
  Id space(checkId(H5Aget_space(a), "H5Aget_space"));
  if (H5Tget_class(t) != H5T_FLOAT || H5Sget_simple_extent_npoints(space) != 1)
    throw Error(std::string("attribute ") + name + " is not a single number");
  checkOk(H5Aread(a, H5T_NATIVE_DOUBLE, &value), std::string("cannot read attribute ") + name);
  return true;
}

bool readAttr(hid_t obj, const char* name, std::string& value) {
  if (H5Aexists(obj, name) <= 0) return false;
  Id a(checkId(H5Aopen(obj, name, H5P_DEFAULT), std::string("cannot open attribute ") + name));
  value = readString(a, true, std::string("attribute ") + name);
  return true;
}

Id createStringDataset(hid_t parent, const char* name, std::size_t length) {
  Id t = stringType(length);
  Id space(checkId(H5Screate(H5S_SCALAR), "H5Screate"));
  return Id(checkId(H5Dcreate2(parent, name, t, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                    std::string("cannot create dataset ") + name));
}

void writeString(hid_t dset, const std::string& text, bool writer, hid_t dxpl) {
  Id t(checkId(H5Dget_type(dset), "H5Dget_type"));
  Id mem(checkId(H5Screate(H5S_SCALAR), "H5Screate"));
  Id file(checkId(H5Screate(H5S_SCALAR), "H5Screate"));
  if (!writer) {
    checkOk(H5Sselect_none(mem), "H5Sselect_none");
    checkOk(H5Sselect_none(file), "H5Sselect_none");
  }
  checkOk(H5Dwrite(dset, t, mem, file, dxpl, text.c_str()), "cannot write string dataset");
}

std::string readStringDataset(hid_t dset) { return readString(dset, false, "string dataset"); }

namespace {
herr_t pushName(hid_t, const char* name, const H5L_info_t*, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}
}  // namespace

std::vector<std::string> linkNames(hid_t group) {
  std::vector<std::string> names;
  checkOk(H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, nullptr, pushName, &names),
          "cannot list group");
  return names;
}

int rankOf(MPI_Comm comm) {
  int r = 0;
  MPI_Comm_rank(comm, &r);
  return r;
}

int sizeOf(MPI_Comm comm) {
  int n = 1;
  MPI_Comm_size(comm, &n);
  return n;
}

std::string agree(MPI_Comm comm, bool ok, const std::string& msg) {
  const int size = sizeOf(comm);
  int mine = ok ? size : rankOf(comm), first = size;
  MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, comm);
  if (first == size) return {};
  std::string out = msg;
  bcast(comm, out, first);
  return out.empty() ? std::string("unknown error") : out;
}

void bcast(MPI_Comm comm, std::string& s, int root) {
  long long n = static_cast<long long>(s.size());
  MPI_Bcast(&n, 1, MPI_LONG_LONG, root, comm);
  s.resize(static_cast<std::size_t>(n));
  // Chunked so strings past 2 GiB (a huge deck is not impossible) do not overflow int counts.
  constexpr long long kStep = 1 << 30;
  for (long long off = 0; off < n; off += kStep)
    MPI_Bcast(s.data() + off, static_cast<int>(std::min(kStep, n - off)), MPI_CHAR, root, comm);
}

std::int64_t exscan(MPI_Comm comm, std::int64_t v) {
  long long in = v, out = 0;
  MPI_Exscan(&in, &out, 1, MPI_LONG_LONG, MPI_SUM, comm);
  return rankOf(comm) == 0 ? 0 : static_cast<std::int64_t>(out);  // rank 0's out is undefined
}

std::int64_t allSum(MPI_Comm comm, std::int64_t v) {
  long long in = v, out = 0;
  MPI_Allreduce(&in, &out, 1, MPI_LONG_LONG, MPI_SUM, comm);
  return static_cast<std::int64_t>(out);
}

void Bytes::take(void* p, std::size_t n) {
  if (pos_ + n > buf_.size()) throw std::runtime_error("truncated broadcast buffer");
  if (n) std::memcpy(p, buf_.data() + pos_, n);
  pos_ += n;
}

}  // namespace meltdem::io::h5
