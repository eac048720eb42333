// Contact parameters per material pair, as data: the seed's Tab. 1 (seed §3.3,
// PHYSICS.md §3) and any table a scene brings.
//
// Materials are named by short codes. The seed's particle materials are sand-lime brick
// "SB" and brick "B"; their partners are SB, B, conveyor belt "CB" and sorter wall "SW".
// A pair is unordered: (SB, B) and (B, SB) are one entry (the seed averaged the values of
// the two particle materials for their mutual contact, so Tab. 1 is symmetric there).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "engine/core/engine_error.h"

namespace sorter::engine {

struct MaterialPairValues {
  double restitution = 0.0;       // COR [-]
  double sliding_friction = 0.0;  // mu [-]
  double rolling_friction = 0.0;  // mu_r [-]
};

struct MaterialPairEntry {
  std::string a;  // material code
  std::string b;  // material code
  MaterialPairValues values;
};

class MaterialPairTable {
 public:
  // Adds or replaces the unordered pair (a, b).
  void Set(std::string_view a, std::string_view b, const MaterialPairValues& values);
  // InvalidConfig naming the pair if it is not in the table.
  EngineError Lookup(std::string_view a, std::string_view b, MaterialPairValues* out) const;
  const std::vector<MaterialPairEntry>& entries() const { return entries_; }

 private:
  const MaterialPairEntry* Find(std::string_view a, std::string_view b) const;
  std::vector<MaterialPairEntry> entries_;
};

// The seed's Tab. 1: pairs (SB|B) x (SB, B, CB, SW); 7 distinct unordered pairs.
MaterialPairTable SeedMaterialPairTable();

}  // namespace sorter::engine
