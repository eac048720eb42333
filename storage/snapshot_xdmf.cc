// The XDMF 3 index of a file's /snapshots (FORMAT.md, "Particle snapshots"), generated from
// the HDF5 file alone. Frames are a temporal collection of uniform grids, one point cloud
// each. A sorting run's file, which carries the scene, adds three grids beside it: the
// nozzle outlets as a temporal collection (each valve's opening at each frame's time), and
// the sorter's quads and the jet grid once, static. Four top-level grids with fixed names,
// so that ParaView's readers give four blocks named particles, nozzles, sorter and jet at
// every time step.
#include <fstream>
#include <sstream>

#include "storage/hdf5_io.h"
#include "storage/snapshot_file.h"
#include "storage/snapshot_names.h"

namespace sorter::storage {
namespace {

class XdmfText {
 public:
  explicit XdmfText(std::string h5_name) : h5_(std::move(h5_name)) { x_.precision(17); }
  std::ostringstream& out() { return x_; }

  void Item(const std::string& path, const std::string& dims, const char* type, int precision) {
    x_ << "          <DataItem Dimensions=\"" << dims << "\" NumberType=\"" << type << "\" Precision=\"" << precision
       << "\" Format=\"HDF\">" << h5_ << ":" << path << "</DataItem>\n";
  }
  void Attribute(const std::string& path, const char* name, const char* kind, const char* center,
                 const std::string& dims, const char* type, int precision) {
    x_ << "        <Attribute Name=\"" << name << "\" AttributeType=\"" << kind << "\" Center=\"" << center << "\">\n";
    Item(path, dims, type, precision);
    x_ << "        </Attribute>\n";
  }

  // One polyvertex cell holding every sphere centre: a point cloud that ParaView draws
  // with the Point Gaussian representation or a Glyph filter scaled by radius.
  void Particles(const SnapshotFrameInfo& f, const char* name, bool with_time) {
    const std::string n = std::to_string(f.spheres), n3 = n + " 3";
    x_ << "      <Grid Name=\"" << name << "\" GridType=\"Uniform\">\n";
    if (with_time) x_ << "        <Time Value=\"" << f.time << "\"/>\n";
    x_ << "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"1\" NodesPerElement=\"" << f.spheres << "\"/>\n"
       << "        <Geometry GeometryType=\"XYZ\">\n";
    Item(f.group + "/centre", n3, "Float", 8);
    x_ << "        </Geometry>\n";
    Attribute(f.group + "/radius", "radius", "Scalar", "Node", n, "Float", 8);
    Attribute(f.group + "/velocity", "velocity", "Vector", "Node", n3, "Float", 8);
    Attribute(f.group + "/clump_id", "clump_id", "Scalar", "Node", n, "UInt", 4);
    Attribute(f.group + "/material", "material", "Scalar", "Node", n, "Int", 4);
    for (const std::string& label : f.labels) {
      Attribute(f.group + "/" + label, label.c_str(), "Scalar", "Node", n, "Int", 4);
    }
    x_ << "      </Grid>\n";
  }

  // Quads whose corners are rows 4q..4q+3 of `group`/corners; a time when >= 0. The caller
  // adds attributes and closes the grid.
  void Quads(const std::string& group, const char* name, size_t quads, double time) {
    x_ << "      <Grid Name=\"" << name << "\" GridType=\"Uniform\">\n";
    if (time >= 0.0) x_ << "        <Time Value=\"" << time << "\"/>\n";
    x_ << "        <Topology TopologyType=\"Quadrilateral\" NumberOfElements=\"" << quads << "\">\n";
    Item(group + "/quads", std::to_string(quads) + " 4", "Int", 4);
    x_ << "        </Topology>\n        <Geometry GeometryType=\"XYZ\">\n";
    Item(group + "/corners", std::to_string(4 * quads) + " 3", "Float", 8);
    x_ << "        </Geometry>\n";
  }

  void Jet(const SnapshotSceneInfo& s) {
    const std::string dims = std::to_string(s.jet_dims[2]) + " " + std::to_string(s.jet_dims[1]) + " " +
                             std::to_string(s.jet_dims[0]);
    // XDMF's ORIGIN_DXDYDZ lists a 3DCoRectMesh's origin and spacing slowest axis first (z y x).
    x_ << "      <Grid Name=\"jet\" GridType=\"Uniform\">\n"
       << "        <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"" << dims << "\"/>\n"
       << "        <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n"
       << "          <DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">" << s.jet_origin[2]
       << " " << s.jet_origin[1] << " " << s.jet_origin[0] << "</DataItem>\n"
       << "          <DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" Format=\"XML\">" << s.jet_spacing[2]
       << " " << s.jet_spacing[1] << " " << s.jet_spacing[0] << "</DataItem>\n"
       << "        </Geometry>\n";
    Attribute("/snapshots/jet/velocity", "air_velocity", "Vector", "Node", dims + " 3", "Float", 4);
    x_ << "      </Grid>\n";
  }

 private:
  std::string h5_;
  std::ostringstream x_;
};

}  // namespace

Status WriteXdmfIndex(const std::string& h5_path, const std::string& xdmf_path, const std::string& h5_name) {
  std::vector<SnapshotFrameInfo> frames;
  std::vector<std::string> materials;
  if (Status s = ListSnapshotFrames(h5_path, &frames, &materials); !s.ok()) return s;
  SnapshotSceneInfo scene;
  if (Status s = ReadSnapshotSceneInfo(h5_path, &scene); !s.ok()) return s;
  if (h5_name.find_first_of("<>&\"") != std::string::npos)
    return Status::InvalidArgument("XDMF: HDF5 file name \"" + h5_name + "\" needs XML escaping");
  XdmfText t(h5_name);
  std::ostringstream& x = t.out();
  x << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
    << "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n"
    << "  <Domain>\n"
    << "    <Information Name=\"materials\" Value=\"" << JoinNames(materials) << "\"/>\n";
  if (scene.quads > 0) x << "    <Information Name=\"parts\" Value=\"" << JoinNames(scene.parts) << "\"/>\n";
  x << "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (const SnapshotFrameInfo& f : frames) {
    // A scene's particles are one grid among four: named alike in every step, so that a
    // reader keeps one block name for them ("particles").
    const std::string name = f.group.substr(f.group.find_last_of('/') + 1);
    t.Particles(f, scene.quads == 0 ? name.c_str() : "particles", true);
  }
  x << "    </Grid>\n";
  if (scene.nozzles > 0) {
    x << "    <Grid Name=\"nozzles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const SnapshotFrameInfo& f : frames) {
      t.Quads("/snapshots/nozzles", "nozzles", scene.nozzles, f.time);
      if (f.nozzles == scene.nozzles) {
        t.Attribute(f.group + "/nozzle_open", "open", "Scalar", "Cell", std::to_string(scene.nozzles), "Float", 8);
      }
      x << "      </Grid>\n";
    }
    x << "    </Grid>\n";
  }
  if (scene.quads > 0) {
    t.Quads("/snapshots/scene", "sorter", scene.quads, -1.0);
    t.Attribute("/snapshots/scene/part", "part", "Scalar", "Cell", std::to_string(scene.quads), "Int", 4);
    x << "      </Grid>\n";
  }
  if (scene.jet_dims[0] > 0 && scene.jet_dims[1] > 0 && scene.jet_dims[2] > 0) t.Jet(scene);
  x << "  </Domain>\n</Xdmf>\n";

  const std::string tmp = xdmf_path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << x.str();
    out.close();
    if (!out) return ErrnoError("write " + tmp);
  }
  return PublishFile(tmp, xdmf_path);
}

}  // namespace sorter::storage
