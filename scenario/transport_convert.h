// sorter.v1.Scenario (run kind `transport`) <-> engine::dem::TransportStudyConfig. Absent
// optional fields take the engine struct's defaults, so the engine stays the single source
// of default values; the reverse direction spells every default out for the result file.
//
// The scenario is assumed validated (server/transport_validation.h); what is mapped here
// is refused again with a message naming the field when it cannot be mapped at all
// (wrong run kind, an unknown clump library, a feed naming no material).
#pragma once

#include <string>
#include <vector>

#include "engine/dem/transport/transport_study.h"
#include "sorter/v1/scenario.pb.h"

namespace sorter::scenario {

// Feed defaults (transport.proto): no feed entries = every scenario material in equal
// mass shares; clump_library = the material's name; pair_code by library ("B" for brick,
// "SB" for sand_lime_brick). Returns the feed with every field spelled out.
// The belt and chute of Scenario.sorter with their defaults; belt_velocity is left at its
// default (each run kind sets its own), the wall materials are "CB" and "SW".
engine::geometry::SorterSceneGeometryConfig SorterGeometryOf(const v1::Scenario& scenario);

// The feed rows of an effective scenario from a run's materials (transport or sorting:
// name, mass_fraction, library, pair_code), the clump library as given in `given` (the
// original's effective feed) or else the library's material; each material's density is
// written on its scenario record.
template <typename Material>
void WriteFeedRows(const std::vector<Material>& materials, const v1::TransportRun& given,
                   google::protobuf::RepeatedPtrField<v1::TransportFeed>* feed, v1::Scenario* s) {
  for (size_t i = 0; i < materials.size(); ++i) {
    const Material& m = materials[i];
    v1::TransportFeed* f = feed->Add();
    f->set_material(m.name);
    f->set_mass_fraction(m.mass_fraction);
    const int fi = static_cast<int>(i);
    f->set_clump_library(fi < given.feed_size() ? given.feed(fi).clump_library() : m.library.material);
    f->set_pair_code(m.pair_code);
    for (v1::Material& pm : *s->mutable_materials()) {
      if (pm.name() == m.name) pm.set_density(m.library.density);
    }
  }
}

v1::TransportRun EffectiveTransportFeeds(const v1::Scenario& scenario);

// A feed's pair-table code when it gives none, by clump library (transport.proto, seed
// Tab. 1): "B" for brick, "SB" for sand_lime_brick, else "" (the feed must give one).
std::string DefaultPairCode(const std::string& library);

// Each material's clump library is the built-in one; a material's explicit density (when
// given) replaces the library's, so that mass and density agree with the scenario. The
// belt and the walls are the pair-table codes "CB" and "SW" (seed Tab. 1).
// threads = 0 stays 0 (the caller picks the worker's cores).
bool ToTransportStudyConfig(const v1::Scenario& scenario, engine::dem::TransportStudyConfig* out, std::string* error);

// The scenario that describes `config` completely. `original` supplies what the config
// does not carry (name, description, the other sorter parts, the material records).
v1::Scenario FromTransportStudyConfig(const engine::dem::TransportStudyConfig& config, const v1::Scenario& original);

}  // namespace sorter::scenario
