#include "particles/field_registry.hpp"

#include <stdexcept>

namespace meltdem {

FieldId FieldRegistry::add(const FieldInfo& info) {
  const FieldId existing = find(info.name);
  if (existing >= 0) {
    const FieldInfo& e = fields_[static_cast<std::size_t>(existing)];
    if (e.type != info.type || e.width != info.width)
      throw std::logic_error("field '" + info.name + "' registered twice with different layouts");
    fields_[static_cast<std::size_t>(existing)].flags |= info.flags;
    return existing;
  }
  fields_.push_back(info);
  return static_cast<FieldId>(fields_.size() - 1);
}

FieldId FieldRegistry::find(const std::string& name) const {
  for (std::size_t i = 0; i < fields_.size(); ++i)
    if (fields_[i].name == name) return static_cast<FieldId>(i);
  return -1;
}

std::vector<FieldId> FieldRegistry::withFlag(FieldFlag f) const {
  std::vector<FieldId> out;
  for (std::size_t i = 0; i < fields_.size(); ++i)
    if (fields_[i].has(f)) out.push_back(static_cast<FieldId>(i));
  return out;
}

}  // namespace meltdem
