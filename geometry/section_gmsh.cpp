// The gmsh-free half of section_gmsh.hpp: the meshing functions forward to libperibeam_gmsh.so
// (gmsh_mesher.cpp), opened on first use; the shortcuts and helpers need no gmsh.
#include "geometry/section_gmsh.hpp"

#include "core/lazy_module.hpp"
#include "geometry/gmsh_backend.hpp"

namespace peribeam {

namespace {

LazyModule& gmsh_module() {
  static LazyModule module(kGmshModuleFile, "section meshing (gmsh)");
  return module;
}

}  // namespace

const GmshBackend& gmsh_backend() {
  static const GmshBackend* table = [] {
    using Entry = const GmshBackend* (*)();
    const GmshBackend* t = reinterpret_cast<Entry>(gmsh_module().symbol(kGmshBackendEntry))();
    if (!t || t->size != sizeof(GmshBackend))
      throw InputError(std::string(kGmshModuleFile) + " belongs to another build of peribeam");
    return t;
  }();
  return *table;
}

bool gmsh_module_loaded() { return gmsh_module().loaded(); }

SectionMesh mesh_blocks(const BlockLayout& layout, int order, bool verbose) {
  return gmsh_backend().mesh_blocks(layout, order, verbose);
}

SectionMesh mesh_outlines(const std::vector<OutlinePart>& parts,
                          const std::map<std::string, std::vector<std::string>>& groups, double element_size, int order,
                          bool verbose) {
  return gmsh_backend().mesh_outlines(parts, groups, element_size, order, verbose);
}

SectionMesh import_section(const std::filesystem::path& file, const ImportOptions& options) {
  return gmsh_backend().import_section(file, options);
}

SectionMesh mesh_rectangle(const RectangleSpec& s, int order) { return mesh_blocks(rectangle_blocks(s), order); }
SectionMesh mesh_i_section(const ISectionSpec& s, int order) { return mesh_blocks(i_section_blocks(s), order); }
SectionMesh make_rectangle_section(double b, double h, int order, int nx, int nz) {
  return mesh_rectangle(RectangleSpec{b, h, nx, nz}, order);
}

void translate(SectionMesh& mesh, double dx, double dz) {
  for (auto& x : mesh.nodes) x += Eigen::Vector2d(dx, dz);
}

std::shared_ptr<MeshedSection> make_meshed_section(SectionMesh mesh) {
  auto s = std::make_shared<MeshedSection>();
  s->properties = compute_properties(mesh);
  s->mesh = std::move(mesh);
  return s;
}

}  // namespace peribeam
