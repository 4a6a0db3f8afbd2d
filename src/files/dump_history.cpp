// The dump records of an earlier run, read back from its files (contract in files/dump.hpp).
#include <algorithm>
#include <filesystem>
#include <optional>

#include "files/dump.hpp"
#include "files/h5_util.hpp"

namespace meltdem::io {

namespace {

// STEP of a name particles_STEP.h5, if it is one.
std::optional<std::int64_t> stepOfName(const std::string& n) {
  const std::string head = "particles_", tail = ".h5";
  if (n.size() <= head.size() + tail.size() || n.rfind(head, 0) != 0 || n.substr(n.size() - tail.size()) != tail) return {};
  const std::string digits = n.substr(head.size(), n.size() - head.size() - tail.size());
  if (digits.size() > 18 || digits.find_first_not_of("0123456789") != std::string::npos) return {};
  return std::stoll(digits);
}

std::optional<DumpRecord> readRecord(const std::filesystem::path& path, std::int64_t step, const std::vector<std::string>& order) {
  DumpRecord rec;
  rec.file = path.filename().string();
  try {
    h5::Id fapl = h5::serialAccess();
    h5::Id file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl));
    if (file.get() < 0) return {};
    if (!h5::readAttr(file, "step", rec.step) || rec.step != step || !h5::readAttr(file, "time", rec.time) ||
        !h5::readAttr(file, "particles", rec.particles))
      return {};
    std::vector<std::string> names = h5::linkNames(file);
    if (std::find(names.begin(), names.end(), "x") == names.end() || std::find(names.begin(), names.end(), "id") == names.end()) return {};
    // "id" first, then the requested fields in their order, then the rest by name.
    auto rank = [&](const std::string& n) -> std::size_t {
      if (n == "id") return 0;
      const auto at = std::find(order.begin(), order.end(), n);
      return at == order.end() ? order.size() + 1 : static_cast<std::size_t>(at - order.begin()) + 1;
    };
    std::stable_sort(names.begin(), names.end(), [&](const std::string& a, const std::string& b) { return rank(a) < rank(b); });
    for (const std::string& n : names) {
      if (n == "x") continue;
      h5::Id d(H5Dopen2(file, n.c_str(), H5P_DEFAULT));
      if (d.get() < 0) return {};
      h5::Id space(H5Dget_space(d)), type(H5Dget_type(d));
      hsize_t dims[2] = {0, 0};
      const int nd = H5Sget_simple_extent_ndims(space);
      if (nd < 1 || nd > 2 || H5Sget_simple_extent_dims(space, dims, nullptr) < 0 || static_cast<std::int64_t>(dims[0]) != rec.particles) return {};
      rec.fields.emplace_back(n, nd == 1 ? 1 : static_cast<int>(dims[1]));
      if (H5Tget_class(type) == H5T_INTEGER) rec.intFields.push_back(n);
    }
  } catch (const h5::Error&) {
    return {};
  }
  return rec;
}

}  // namespace

std::vector<DumpRecord> readDumpHistory(const std::string& dir, std::int64_t upToStep, const std::vector<std::string>& fields) {
  h5::silence();
  std::vector<std::pair<std::int64_t, std::filesystem::path>> found;
  std::error_code ec;
  for (std::filesystem::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const auto step = stepOfName(it->path().filename().string());
    if (step && *step <= upToStep && it->is_regular_file(ec)) found.emplace_back(*step, it->path());
  }
  std::sort(found.begin(), found.end());
  std::vector<DumpRecord> out;
  for (const auto& [step, path] : found)
    if (auto rec = readRecord(path, step, fields)) out.push_back(std::move(*rec));
  return out;
}

}  // namespace meltdem::io
