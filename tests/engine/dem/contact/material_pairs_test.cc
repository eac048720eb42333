// The seed's Tab. 1 as data; values compared exactly (they are decimal literals).
#include "engine/dem/contact/material_pairs.h"

#include <gtest/gtest.h>

namespace sorter::engine {
namespace {

TEST(MaterialPairs, SeedTableHasTheSeedNumbers) {
  const MaterialPairTable t = SeedMaterialPairTable();
  MaterialPairValues v;
  ASSERT_TRUE(t.Lookup("B", "CB", &v).ok());
  EXPECT_EQ(v.restitution, 0.1);
  EXPECT_EQ(v.sliding_friction, 0.56);
  EXPECT_EQ(v.rolling_friction, 5.8e-3);
  ASSERT_TRUE(t.Lookup("SB", "CB", &v).ok());
  EXPECT_EQ(v.sliding_friction, 0.4);
  EXPECT_EQ(v.restitution, 0.19);
  EXPECT_EQ(v.rolling_friction, 7.5e-3);
  ASSERT_TRUE(t.Lookup("SB", "SB", &v).ok());
  EXPECT_EQ(v.rolling_friction, 2e-2);
  ASSERT_TRUE(t.Lookup("B", "B", &v).ok());
  EXPECT_EQ(v.restitution, 0.24);
  EXPECT_EQ(v.rolling_friction, 3.8e-3);
  ASSERT_TRUE(t.Lookup("B", "SW", &v).ok());
  EXPECT_EQ(v.sliding_friction, 0.56);
  EXPECT_EQ(t.entries().size(), 7u);
}

TEST(MaterialPairs, PairsAreUnordered) {
  const MaterialPairTable t = SeedMaterialPairTable();
  MaterialPairValues a, b;
  ASSERT_TRUE(t.Lookup("SB", "B", &a).ok());
  ASSERT_TRUE(t.Lookup("B", "SB", &b).ok());
  EXPECT_EQ(a.restitution, 0.215);
  EXPECT_EQ(b.restitution, 0.215);
  EXPECT_EQ(b.sliding_friction, 0.18);
  ASSERT_TRUE(t.Lookup("CB", "B", &a).ok());
  EXPECT_EQ(a.restitution, 0.1);
}

TEST(MaterialPairs, MissingPairIsAnErrorNamingIt) {
  const MaterialPairTable t = SeedMaterialPairTable();
  MaterialPairValues v;
  const EngineError e = t.Lookup("CB", "SW", &v);  // belt-wall is not in Tab. 1
  EXPECT_EQ(e.kind, EngineErrorKind::kInvalidConfig);
  EXPECT_NE(e.message.find("(CB, SW)"), std::string::npos) << e.message;
}

}  // namespace
}  // namespace sorter::engine
