#include "scenario/run_kinds.h"

namespace sorter::scenario {

const RunKind* FindRunKind(v1::Scenario::RunCase run_case) {
  for (const RunKind& k : kRunKinds) {
    if (k.run_case == run_case) return &k;
  }
  return nullptr;
}

const RunKind* FindRunKindByName(const std::string& name) {
  for (const RunKind& k : kRunKinds) {
    if (name == k.name) return &k;
  }
  return nullptr;
}

std::string RunKindOf(const v1::Scenario& scenario) {
  const RunKind* k = FindRunKind(scenario.run_case());
  return k == nullptr ? "" : k->name;
}

std::string RunKindNames() {
  std::string names;
  for (const RunKind& k : kRunKinds) {
    if (!names.empty()) names += ", ";
    names += k.name;
  }
  return names;
}

}  // namespace sorter::scenario
