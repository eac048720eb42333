#include "engine/dem/contact/material_pairs.h"

namespace sorter::engine {

const MaterialPairEntry* MaterialPairTable::Find(std::string_view a, std::string_view b) const {
  for (const MaterialPairEntry& e : entries_) {
    if ((e.a == a && e.b == b) || (e.a == b && e.b == a)) return &e;
  }
  return nullptr;
}

void MaterialPairTable::Set(std::string_view a, std::string_view b,
                            const MaterialPairValues& values) {
  for (MaterialPairEntry& e : entries_) {
    if ((e.a == a && e.b == b) || (e.a == b && e.b == a)) {
      e.values = values;
      return;
    }
  }
  entries_.push_back({std::string(a), std::string(b), values});
}

EngineError MaterialPairTable::Lookup(std::string_view a, std::string_view b,
                                      MaterialPairValues* out) const {
  const MaterialPairEntry* e = Find(a, b);
  if (e == nullptr) {
    return EngineError::Invalid("no contact parameters for material pair (" + std::string(a) +
                                ", " + std::string(b) + ")");
  }
  *out = e->values;
  return EngineError::Ok();
}

MaterialPairTable SeedMaterialPairTable() {
  // Seed Tab. 1, column "Sand-lime brick" = particle SB, column "Brick" = particle B.
  // Rows P-SB/P-B of the two columns agree where they meet (both 0.215, 0.18, 1.2e-2).
  MaterialPairTable t;
  t.Set("SB", "SB", {0.19, 0.19, 2e-2});
  t.Set("SB", "B", {0.215, 0.18, 1.2e-2});
  t.Set("SB", "CB", {0.19, 0.4, 7.5e-3});
  t.Set("SB", "SW", {0.19, 0.4, 7.5e-3});
  t.Set("B", "B", {0.24, 0.17, 3.8e-3});
  t.Set("B", "CB", {0.1, 0.56, 5.8e-3});
  t.Set("B", "SW", {0.1, 0.56, 5.8e-3});
  return t;
}

}  // namespace sorter::engine
