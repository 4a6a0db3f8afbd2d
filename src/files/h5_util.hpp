#pragma once
// Private helpers for the HDF5 checkpoint and dump code (not part of any module contract):
// owning handles, error capture without HDF5's stderr printout, dataset/attribute helpers
// for collective slab I/O, and the small MPI agreement helpers that keep every rank in
// lockstep so an error on one rank becomes the same exception on all of them.
#include <hdf5.h>
#include <mpi.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace meltdem::io::h5 {

// Deflate level for particle and contact datasets (0 = contiguous, no filter). Measured on
// 100k particles x 22 values (17.6 MB; tests/mpi/test_checkpoint_bench.cpp): shuffle +
// deflate 1 shrinks the file by only 34% (position/velocity mantissas are noise) but cuts
// write speed from 200-700 MB/s to 16-36 MB/s on 1-2 ranks (reads 220-490 -> 50-150 MB/s),
// so it costs far more time than writing the saved bytes on any disk faster than ~30 MB/s. So it is off; set 1 here
// for a slow shared file system where space matters more.
inline constexpr int kDeflateLevel = 0;
// Target chunk size: large enough to amortise per-chunk collective bookkeeping, small
// enough that a rank's slab spans a few chunks.
inline constexpr std::size_t kChunkBytes = std::size_t{1} << 20;

// A failed HDF5 call: `what` names the operation, the rest is HDF5's deepest reason.
struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Turns off HDF5's automatic error printing for this thread (idempotent, cheap).
void silence();
// Message for the error stack HDF5 just produced (must be called before any other HDF5
// call, which would clear it); then clears the stack.
std::string lastReason();
[[noreturn]] void fail(const std::string& what);
inline hid_t checkId(hid_t id, const std::string& what) {
  if (id < 0) fail(what);
  return id;
}
inline void checkOk(herr_t rc, const std::string& what) {
  if (rc < 0) fail(what);
}

// Owning hid_t; the closer is picked from the identifier's type, errors on close ignored
// (the explicit H5Fclose on the success path is checked by the caller).
class Id {
 public:
  Id() = default;
  explicit Id(hid_t id) : id_(id) {}
  Id(const Id&) = delete;
  Id& operator=(const Id&) = delete;
  Id(Id&& o) noexcept : id_(o.release()) {}
  Id& operator=(Id&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = o.release();
    }
    return *this;
  }
  ~Id() { reset(); }
  hid_t get() const { return id_; }
  operator hid_t() const { return id_; }
  hid_t release() {
    const hid_t i = id_;
    id_ = -1;
    return i;
  }
  void reset();

 private:
  hid_t id_ = -1;
};

// Collective for a parallel file: closes it; returns "" or what went wrong. HDF5 1.10 frees
// the file even when the flush inside the close fails but keeps the identifier, which its
// shutdown at MPI_Finalize then closes again and crashes on; so the writers flush metadata
// before writing raw data, leaving nothing that needs new disk space at close.
std::string closeFile(Id& file);

// Property lists.
Id fileAccess(MPI_Comm comm);  // mpio driver on comm (collective metadata writes)
Id serialAccess();             // default driver, no file locking (read-only inspection)
Id collectiveTransfer();

// Element types of particle and state datasets.
enum class Elem { F64, I64 };
hid_t memType(Elem e);
hid_t fileType(Elem e);

// Collective: creates a 1-D [rows] (cols == 0) or 2-D [rows x cols] dataset; chunked with
// shuffle + deflate at level `deflate` when deflate > 0 and rows > 0, else contiguous.
Id createDataset(hid_t parent, const std::string& name, Elem e, std::int64_t rows, int cols,
                 int deflate);
// Collective: writes rows [offset, offset + count) from contiguous memory (count may be 0).
// cols is 0 for a 1-D dataset, as in createDataset.
void writeRows(hid_t dset, Elem e, std::int64_t offset, std::int64_t count, int cols,
               const void* data, hid_t dxpl);
// Collective on a parallel file: reads rows [offset, offset + count) into contiguous memory.
void readRows(hid_t dset, Elem e, std::int64_t offset, std::int64_t count, int cols, void* data,
              hid_t dxpl);

// Attributes on an object (collective in a parallel file: same values on every rank).
void writeAttr(hid_t obj, const char* name, std::int64_t value);
void writeAttr(hid_t obj, const char* name, int value);
void writeAttr(hid_t obj, const char* name, double value);
void writeAttr(hid_t obj, const char* name, const std::string& value);
// Reads an attribute; false when absent, Error when present with the wrong class.
bool readAttr(hid_t obj, const char* name, std::int64_t& value);
bool readAttr(hid_t obj, const char* name, std::string& value);
bool readAttr(hid_t obj, const char* name, double& value);

// Fixed-length string dataset (scalar) for `length` characters; written by `writer` only
// (the others take part in the collective write selecting nothing).
Id createStringDataset(hid_t parent, const char* name, std::size_t length);
void writeString(hid_t dset, const std::string& text, bool writer, hid_t dxpl);
std::string readStringDataset(hid_t dset);

// Names of the links in a group, in name order.
std::vector<std::string> linkNames(hid_t group);

// ---- MPI lockstep helpers ----
int rankOf(MPI_Comm comm);
int sizeOf(MPI_Comm comm);
// Returns "" on every rank when every rank passed ok; else the message of the lowest failing
// rank, on every rank.
std::string agree(MPI_Comm comm, bool ok, const std::string& msg);
void bcast(MPI_Comm comm, std::string& s, int root = 0);
std::int64_t exscan(MPI_Comm comm, std::int64_t v);
std::int64_t allSum(MPI_Comm comm, std::int64_t v);

// Byte buffer for broadcasting small structured values.
class Bytes {
 public:
  void put(std::int64_t v) { append(&v, sizeof v); }
  void put(const std::string& s) {
    put(static_cast<std::int64_t>(s.size()));
    append(s.data(), s.size());
  }
  template <class T>
  void put(const std::vector<T>& v) {
    put(static_cast<std::int64_t>(v.size()));
    append(v.data(), v.size() * sizeof(T));
  }
  std::int64_t getI() {
    std::int64_t v = 0;
    take(&v, sizeof v);
    return v;
  }
  std::string getS() {
    std::string s(static_cast<std::size_t>(getI()), '\0');
    take(s.data(), s.size());
    return s;
  }
  template <class T>
  std::vector<T> getV() {
    std::vector<T> v(static_cast<std::size_t>(getI()));
    take(v.data(), v.size() * sizeof(T));
    return v;
  }
  std::string& raw() { return buf_; }

 private:
  void append(const void* p, std::size_t n) { buf_.append(static_cast<const char*>(p), n); }
  void take(void* p, std::size_t n);
  std::string buf_;
  std::size_t pos_ = 0;
};

}  // namespace meltdem::io::h5
