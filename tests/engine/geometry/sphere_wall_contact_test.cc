#include "engine/geometry/sphere_wall_contact.h"

#include <gtest/gtest.h>

#include "test_meshes.h"

namespace sorter::engine::geometry {
namespace {

using Eigen::Vector3d;

TriangleMesh Build(std::vector<Vector3d> v, std::vector<std::array<std::int32_t, 3>> t) {
  TriangleMesh m;
  WallProperties p;
  p.id = WallId{3};
  const Status s = BuildMesh(std::move(v), std::move(t), DefaultMeshBuildOptions(), p, &m);
  EXPECT_TRUE(s.ok()) << s.message;
  return m;
}

// Contacts of every triangle on its own, without the shared-feature rule: shows that a
// test below really exercises the rule (more than one raw contact).
int RawContacts(const Vector3d& centre, double r, const TriangleMesh& m) {
  int n = 0;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    WallContact c;
    const auto& tri = m.triangles[t];
    n += SphereTriangleContact(centre, r, m.vertices[tri[0]], m.vertices[tri[1]], m.vertices[tri[2]], m.normals[t], &c);
  }
  return n;
}

// Unit square in z = 0 split along its diagonal 0-2: the shared edge.
TriangleMesh Square() { return Build({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {{0, 1, 2}, {0, 2, 3}}); }

TEST(SphereMeshContacts, AdjacencyOfTheSquare) {
  const TriangleMesh m = Square();
  EXPECT_EQ(m.edge_neighbours[0][2], 1);  // edge 2 of triangle 0 is 2 -> 0
  EXPECT_EQ(m.edge_neighbours[1][0], 0);
  EXPECT_EQ(m.open_edge_count, 4);
  EXPECT_FALSE(m.closed());
}

TEST(SphereMeshContacts, SphereOnTheSharedEdgeOfCoplanarTrianglesGetsOneContact) {
  const TriangleMesh m = Square();
  std::vector<WallContact> out;
  ASSERT_EQ(RawContacts({0.5, 0.5, 0.375}, 0.5, m), 2);
  ASSERT_EQ(SphereMeshContacts({0.5, 0.5, 0.375}, 0.5, m, &out), 1);
  EXPECT_EQ(out[0].depth, 0.125);
  EXPECT_EQ(out[0].normal, Vector3d::UnitZ());
  EXPECT_EQ(out[0].point, Vector3d(0.5, 0.5, 0.0));
  EXPECT_EQ(out[0].triangle, 0);  // the lower index owns the shared edge
  EXPECT_EQ(out[0].wall, WallId{3});
}

TEST(SphereMeshContacts, SphereBesideTheSharedEdgeGetsOnlyTheFaceContact) {
  // Centre above triangle 1, close to the diagonal: triangle 0's closest point is on the
  // diagonal (a rim contact with a tilted normal) and must be dropped.
  const TriangleMesh m = Square();
  std::vector<WallContact> out;
  ASSERT_EQ(RawContacts({0.4, 0.5, 0.25}, 0.5, m), 2);
  ASSERT_EQ(SphereMeshContacts({0.4, 0.5, 0.25}, 0.5, m, &out), 1);
  EXPECT_EQ(out[0].triangle, 1);
  EXPECT_EQ(out[0].normal, Vector3d::UnitZ());
  EXPECT_EQ(out[0].depth, 0.25);
}

TEST(SphereMeshContacts, SphereOnAVertexSharedBySixTrianglesGetsOneContact) {
  std::vector<Vector3d> v;
  std::vector<std::array<std::int32_t, 3>> t;
  testing::Fan(6, 0.0, &v, &t);
  const TriangleMesh flat = Build(v, t);
  std::vector<WallContact> out;
  ASSERT_EQ(RawContacts({0, 0, 0.25}, 0.5, flat), 6);
  ASSERT_EQ(SphereMeshContacts({0, 0, 0.25}, 0.5, flat, &out), 1);
  EXPECT_EQ(out[0].point, Vector3d::Zero());
  EXPECT_EQ(out[0].depth, 0.25);
  EXPECT_EQ(out[0].normal, Vector3d::UnitZ());

  // A convex apex (the vertex region of every triangle): still one contact.
  testing::Fan(6, 0.5, &v, &t);
  const TriangleMesh apex = Build(v, t);
  out.clear();
  ASSERT_EQ(RawContacts({0, 0, 0.75}, 0.5, apex), 6);
  ASSERT_EQ(SphereMeshContacts({0, 0, 0.75}, 0.5, apex, &out), 1);
  EXPECT_EQ(out[0].point, Vector3d(0, 0, 0.5));
  EXPECT_EQ(out[0].depth, 0.25);
  EXPECT_EQ(out[0].normal, Vector3d::UnitZ());
}

TEST(SphereMeshContacts, SphereOnACubeEdgeGetsOneContactNotTheDiagonals) {
  TriangleMesh cube;
  ASSERT_TRUE(BuildMeshFromSoup(testing::CubeSoup(), DefaultMeshBuildOptions(), {}, &cube).ok());
  // Edge y = 0, z = 1 of the cube; the sphere is large enough to overlap the triangles
  // that only touch the edge at a corner.
  const Vector3d centre(0.25, -0.125, 1.125);
  std::vector<WallContact> out;
  ASSERT_GE(RawContacts(centre, 0.6, cube), 4);
  ASSERT_EQ(SphereMeshContacts(centre, 0.6, cube, &out), 1);
  EXPECT_EQ(out[0].point, Vector3d(0.25, 0, 1));
  EXPECT_NEAR((out[0].normal - Vector3d(0, -1, 1).normalized()).norm(), 0.0, 1e-15);
  EXPECT_NEAR(out[0].depth, 0.6 - 0.125 * std::sqrt(2.0), 1e-15);
}

TEST(SphereMeshContacts, SphereNearACubeCornerGetsOneContact) {
  TriangleMesh cube;
  ASSERT_TRUE(BuildMeshFromSoup(testing::CubeSoup(), DefaultMeshBuildOptions(), {}, &cube).ok());
  std::vector<WallContact> out;
  ASSERT_GE(RawContacts({1.25, 1.25, 1.25}, 0.5, cube), 6);
  ASSERT_EQ(SphereMeshContacts({1.25, 1.25, 1.25}, 0.5, cube, &out), 1);
  EXPECT_EQ(out[0].point, Vector3d(1, 1, 1));
}

TEST(SphereMeshContacts, ConcaveCornerKeepsOneContactPerFace) {
  // Floor z = 0 and a wall x = 0, meeting along the y axis.
  const TriangleMesh m = Build({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {0, 1, 1}},
                               {{0, 1, 2}, {0, 2, 3}, {0, 3, 5}, {0, 5, 4}});
  std::vector<WallContact> out;
  ASSERT_EQ(SphereMeshContacts({0.25, 0.5, 0.25}, 0.375, m, &out), 2);
  for (const WallContact& c : out) EXPECT_EQ(c.depth, 0.125);
  EXPECT_EQ(out[0].normal, Vector3d::UnitZ());
  EXPECT_EQ(out[1].normal.cwiseAbs(), Vector3d::UnitX());
}

TEST(SphereMeshContacts, OpenRimIsAContact) {
  const TriangleMesh m = Square();
  std::vector<WallContact> out;
  ASSERT_EQ(SphereMeshContacts({1.25, 0.5, 0.0}, 0.5, m, &out), 1);
  EXPECT_EQ(out[0].point, Vector3d(1, 0.5, 0));
  EXPECT_EQ(out[0].normal, Vector3d::UnitX());
  EXPECT_EQ(out[0].depth, 0.25);
}

TEST(SphereMeshContacts, FarSphereIsRejectedByTheBox) {
  std::vector<WallContact> out;
  EXPECT_EQ(SphereMeshContacts({5, 5, 5}, 0.5, Square(), &out), 0);
}

}  // namespace
}  // namespace sorter::engine::geometry
