// Section type import (a gmsh .geo, STEP or BREP file): options and factory.
#include <filesystem>

#include "core/build_context.hpp"
#include "plugins/sections/section_common.hpp"

namespace peribeam::sections {

namespace {

struct ImportSectionOptions {
  std::string file, default_part;
  ImportMesh mesh;
  std::vector<double> offset{0, 0};
  template <class F>
  void fields(F& f) {
    f("file", file, "a .geo, .step/.stp or .brep file (relative to the scene); its physical surfaces become parts")
        .require();
    f("default_part", default_part,
      "part name for all surfaces when the file has no physical surfaces (empty: such a file is an error)");
    mesh_and_offset_fields(f, mesh, offset);
  }
};

std::shared_ptr<Section> make_import(const ImportSectionOptions& o, const ParamSet& p, BuildContext& ctx) {
  return build_section(p, o.offset, [&] {
    std::filesystem::path file = o.file;
    if (file.is_relative()) file = ctx.scene_dir / file;
    ImportOptions io;
    io.order = o.mesh.order;
    if (o.mesh.element_size) io.element_size = *o.mesh.element_size;
    io.default_part = o.default_part;
    return import_section(file, io);
  });
}

}  // namespace

void register_import(Registry& reg) {
  add_options<Section, ImportSectionOptions>(
      reg, Kind::section, "import",
      "section from a gmsh .geo, STEP or BREP file in its z = 0 plane (x → x, y → z); parts = physical surfaces",
      make_import);
}

}  // namespace peribeam::sections
